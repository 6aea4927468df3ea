#pragma once
// The DEM solver for one cross-section: particles, walls, materials and the time loop.
// Velocity Verlet as the paper's eqs. 1-3 (half kick, drift, new forces, half kick), the
// same for rotation. Contact forces come from the law and parts the scene enables; the
// kernel is compiled once per combination, so a part that is off costs nothing.
#include <array>
#include <cstdint>
#include <vector>

#include "core/contact_bond.hpp"
#include "core/contact_store.hpp"
#include "core/energy.hpp"
#include "core/material.hpp"
#include "core/particles.hpp"
#include "core/state_visitor.hpp"
#include "core/pore_water.hpp"
#include "core/team_queue.hpp"
#include "core/team_sync.hpp"
#include "core/walls.hpp"

namespace runout::core {

/// Sleeping (off by default; core/sleep.cpp): a movable disk at rest, with all its contacts
/// at rest, is frozen (no integration). Pairs of two frozen disks, their bonds, pore-water
/// forces and wall contacts are not recomputed: their stored forces and history are what a
/// recomputation would give, and awake neighbours still feel them. A disk is at rest in a
/// step when |v| and |omega| r are below the sleep speed and the unbalanced force |F + m g|
/// and moment |M|/r are below half of force_ratio m|g| (looked at every 8th step); it falls
/// asleep after `steps` such steps in a row when every disk it touches or is bonded to has too (or sleeps, or is
/// fixed). It wakes when the unbalanced force or moment on it exceeds force_ratio m|g| (a
/// neighbour pushes or lets go), when a disk faster than the sleep speed comes within the
/// neighbour-list distance (R_i + R_j + skin), when one of its bonds breaks, when a touching
/// disk woke for one of these reasons, or when a wall it may touch moves. Every disk wakes
/// when the scene changes (wake_all(): gravity, friction, pore water, bond strength, external
/// forces, wall velocities, invalidate()); call wake_all() after changing particles by hand.
struct SleepOptions {
  bool enabled = false;
  /// Speed [m/s] below which a disk counts as at rest (also |omega| r); 0 = 0.01 |g| dt.
  double speed_m_s = 0.0;
  std::uint32_t steps = 200;  ///< consecutive steps at rest before a disk may sleep [-]
  double force_ratio = 0.05;  ///< wake above this unbalanced force / weight; sleep below half [-]
};

struct Settings {
  ContactLaw law = ContactLaw::Linear;
  double dt = 0.0;               ///< time step [s]; 0 = dt_safety * stable limit
  double dt_safety = 0.5;        ///< fraction of the stable limit used when dt = 0 [-]
  double gravity_x = 0.0;        ///< [m/s^2]
  double gravity_y = -9.81;      ///< [m/s^2]
  double local_damping = 0.0;    ///< PFC local damping coefficient alpha, 0..1 [-]
  /// Verlet skin [m]; 0 = 0.2 * largest radius. With attraction the list also holds the
  /// pairs within the attraction range: the list cut-off is R_i + R_j + arr_d0_max + skin.
  double skin = 0.0;
  bool track_energy = true;      ///< accumulate dissipated energy each step
  double max_initial_overlap = 0.1;  ///< allowed initial overlap / smaller radius [-]
  int reorder_every = 1;         ///< spatially re-sort particles every k-th list rebuild; 0 = never
  /// Below this many particles (or pairs, bonds) a pass runs on one thread: the work is
  /// smaller than the cost of waking and joining a second one. Results do not depend on
  /// the thread count, so this changes only the speed.
  std::int64_t parallel_min = 4096;
  SleepOptions sleep;  ///< sleeping disks at rest (off by default)
  /// Accumulate the wall-clock time of each phase of step() in stats() (four clock reads
  /// per step: off by default, for small scenes whose step takes a microsecond).
  bool time_phases = false;
  /// Record when each step starts and each list build runs (StepClock): one clock read a
  /// step, on the thread that leads it. For the spread of step times in benchmarks; off by
  /// default. It changes no result.
  bool time_steps = false;
};

/// With Settings::time_steps, wall-clock marks [s] (omp_get_wtime) of the steps and the
/// list builds, in order. Step k ran from step_start_s[k] to step_start_s[k + 1] (the last
/// to end_s), on whichever thread led it: thread 0 of a team. A build belongs to the step
/// in whose span it starts; a build before the first step is the construction's (Simulation()).
/// For benchmarks: not part of the state.
struct StepClock {
  std::vector<double> step_start_s;
  std::vector<double> build_start_s;
  std::vector<double> build_end_s;
  double end_s = 0.0;  ///< end of the last step
};

/// Counters of the neighbour search, for diagnostics and benchmarks.
struct SearchStats {
  std::uint64_t rebuilds = 0;
  std::uint64_t steps = 0;
  std::uint64_t fell_asleep = 0;  ///< disks that fell asleep (a disk may sleep many times)
  std::uint64_t woke = 0;         ///< disks woken (not counting wake_all())
  /// Pair blocks per chunk of the pair pass at the last build; 0 = it runs on one thread.
  std::int64_t pair_chunk_blocks = 0;
  /// With Settings::time_phases, the wall-clock time in each phase of step() [s]
  /// (omp_get_wtime): the neighbour-list builds, drift() (half kick and drift), and the
  /// force passes (pore water, bonds, pairs, walls, the particle pass with the second half
  /// kick). For benchmarks: not part of the state, so a restore does not bring them back.
  double seconds_rebuild = 0.0;
  double seconds_drift = 0.0;
  double seconds_forces = 0.0;
  /// Team steps run before the rebuild test of their positions was known, and undone
  /// because it asked for a rebuild (pair_pass<.., Drift>, skewed). Depends on the timing;
  /// not part of the state.
  std::uint64_t team_steps_undone = 0;
  /// List builds in which a thread's part of the new pair list outgrew the room it was
  /// given (its previous count and a little more; rebuild()), so that the parts were joined
  /// through a new array. A count of builds; the lists and every result are the same.
  std::uint64_t list_parts_outgrown = 0;
  /// The cell grid of the last list build: the cells' side [m] (at least the largest
  /// cut-off, 2 r_max + skin + attraction range) and how many cells it numbered (a sparse
  /// box numbers only each line's occupied span: the `compact` grid, rebuild()).
  double cell_size_m = 0.0;
  std::uint64_t grid_cells = 0;
  bool grid_compact = false;
};

class Simulation {
 public:
  /// Particles per block of the energy partial sums (a fixed order: totals do not depend
  /// on the thread count).
  static constexpr std::size_t kBlock = 256;
  /// Most pair blocks per chunk of the pair pass (see pair_pass()).
  static constexpr std::int64_t kMaxChunkBlocks = 64;

  /// Takes the scene; validates it (finite state, radii and densities > 0, initial
  /// overlaps within settings.max_initial_overlap, a time step below the stable limit)
  /// and throws InputError with a message naming the particle, value and limit.
  Simulation(Particles particles, Walls walls, MaterialTable materials, Settings settings);

  /// Evaluates the forces of the current state (done by the first step() otherwise);
  /// lets a caller time the steps alone, as LAMMPS's 'Loop time' does.
  void prepare();
  /// Advances one time step.
  void step();
  /// Advances n steps.
  void run(std::uint64_t n);

  [[nodiscard]] const Particles& particles() const { return p_; }
  [[nodiscard]] Particles& particles_mutable() { return p_; }
  [[nodiscard]] const Walls& walls() const { return w_; }
  [[nodiscard]] const MaterialTable& materials() const { return mat_; }
  [[nodiscard]] const Settings& settings() const { return s_; }
  [[nodiscard]] double time() const { return time_; }  ///< simulated time [s]
  [[nodiscard]] double dt() const { return dt_; }      ///< time step [s]
  [[nodiscard]] double stable_dt() const { return dt_crit_; }  ///< stable limit [s]
  [[nodiscard]] const SearchStats& stats() const { return stats_; }
  [[nodiscard]] const StepClock& step_clock() const { return clock_; }
  [[nodiscard]] const PairList& pairs() const { return pairs_; }
  [[nodiscard]] const WallList& wall_contacts() const { return wc_; }

  /// Current energy: kinetic, potential and strain from the state, dissipation as
  /// accumulated since the start (when settings.track_energy).
  [[nodiscard]] Energy energy() const;
  /// Number of particle-particle and particle-wall contacts in touch that carry force: not
  /// those of two fixed disks, nor (while the walls stand still) of a fixed disk with a wall.
  [[nodiscard]] std::size_t contact_count() const;

  /// Sleeping (SleepOptions): changes the options and wakes every disk. Throws InputError.
  void set_sleep(const SleepOptions& o);
  /// Wakes every sleeping disk (they continue from rest).
  void wake_all();
  [[nodiscard]] bool asleep(std::size_t i) const { return !asleep_.empty() && asleep_[i] != 0; }
  [[nodiscard]] std::size_t sleeping_count() const { return sleeping_; }
  /// The speed below which a disk counts as at rest [m/s] (speed_m_s or 0.01 |g| dt).
  [[nodiscard]] double sleep_speed() const;

  /// Sets the rigid translation velocity of wall polyline k [m/s].
  void set_wall_velocity(int k, double vx, double vy);
  /// Changes the local damping coefficient (e.g. off after settling).
  void set_local_damping(double alpha) { s_.local_damping = alpha; }
  /// Replaces the materials by a table that differs only in friction and rolling friction
  /// (fric, rr_fric: stiffness, damping, density, bond and attraction parameters must be
  /// equal, since they fix masses, the time step and stored energies). Contact history is
  /// kept: a shear force above the new mu Fn slips at the next step, a rolling moment above
  /// the new limit likewise; with rolling resistance switched off the stored rolling moments
  /// are released (their spring energy counted as dissipated by rolling). E.g. a slope that
  /// settled as a holding material continues as the true one. Throws InputError.
  void set_friction(MaterialTable materials);
  /// Sets the gravity vector [m/s^2].
  void set_gravity(double gx, double gy);
  /// Net force exerted by the particles on wall polyline k at the last evaluation [N].
  void wall_force(int k, double& fx, double& fy) const;
  /// Installs a parallel bond (contact_bond.hpp) between every listed pair of bonding
  /// materials whose surface gap is below gap_m [m] (overlapping pairs included). Needs
  /// gap_m <= the Verlet skin. Returns the number of bonds installed.
  std::size_t install_bonds(double gap_m);
  [[nodiscard]] const BondList& bonds() const { return bonds_; }
  /// Every bond that broke since the start, in the order they broke.
  [[nodiscard]] const std::vector<BondBreak>& bond_breaks() const { return breaks_; }
  /// Multiplies the tensile strength and cohesion of every intact bond by factor >= 0 (bond
  /// degradation, e.g. by wetting). Bonds installed later start at full strength. A bond
  /// whose stress now exceeds its strength breaks at the next step, as any other.
  void scale_bond_strength(double factor);

  /// Pore water (core/pore_water.hpp): buoyancy, seepage and optional drag on every
  /// particle below the phreatic surface, evaluated each step. Validates and throws
  /// InputError. Scenes without pore water skip the pass.
  void set_pore_water(PoreWater w);
  void clear_pore_water();
  [[nodiscard]] bool has_pore_water() const { return pore_; }
  [[nodiscard]] const PoreWater& pore_water() const { return pw_; }
  /// Attraction range the neighbour list covers beyond contact [m]; 0 without attraction.
  [[nodiscard]] double attraction_range() const { return range_; }

  /// External force on particle `id` [N] (allocates the optional per-particle arrays).
  void set_external_force(std::uint32_t id, double fx, double fy);

  /// Visits every piece of evolving state (particles, walls, contact and bond history,
  /// clock, energy ledger) by name: a checkpoint saves it, a restore fills it in, and the
  /// restored run continues bit-identically. The scene passed to the constructor (materials,
  /// settings, wall topology) must be the same.
  void visit_state(StateVisitor& v);

  /// Anchors the fixed disks with these ids: bedrock that never moves, such as a slope's
  /// rough base. Each must be fixed (Particles::fix) and at rest, and must stay so (checked
  /// at every list build; InputError). Two anchored disks are never listed as a pair, and
  /// no bond joins them (bonds already installed between two are removed): neither disk
  /// can move, so the forces between them change nothing that moves. Such pairs therefore
  /// enter neither contact_count() nor the strain energy. Contacts and bonds of an anchored
  /// disk with any other disk are as before; the list is filtered in place, so the other
  /// pairs keep their order and history. Throws InputError (unknown id, a disk not fixed or
  /// moving).
  void anchor(const std::vector<std::uint32_t>& ids);
  /// Number of anchored disks (anchor()).
  [[nodiscard]] std::size_t anchored_count() const;

  /// Marks the contact store stale (call after moving particles or changing radii by hand).
  void invalidate() { needs_rebuild_ = true; wg_current_ = false; forces_ready_ = false; wake_all(); }

 private:
  template <class F>
  void dispatch(F&& f);
  /// Advances up to n >= 1 steps, as many as one parallel region can run; returns how many.
  template <ContactLaw L, bool Rolling, bool E>
  std::uint64_t step_impl(std::uint64_t n);
  template <ContactLaw L, bool Rolling, bool E>
  void evaluate_forces();
  /// What pair_pass<.., Drift>() did: steps complete, and thread 0's time in drifts [s].
  struct TeamRun {
    std::uint64_t steps = 0;
    double drift_seconds = 0.0;
  };
  template <ContactLaw L, bool Rolling, bool E, bool Integrate, bool Drift = false>
  bool pair_pass(std::uint64_t steps = 1, TeamRun* run = nullptr);
  template <ContactLaw L, bool Rolling, bool E, bool Integrate>
  void particle_pass();
  void particle_pass_begin();
  template <ContactLaw L, bool Rolling, bool E, bool Integrate>
  void particle_range(std::size_t i0, std::size_t i1, std::int64_t r);
  /// Sums ranges [r0, r0 + nr) of range_sums_ into the wall forces (and energies with E).
  template <bool E>
  void particle_pass_end(std::int64_t nr, std::int64_t r0 = 0, const double* eblk = nullptr,
                         std::size_t nbs = 0);
  /// Per range of the particle pass: 6 energies [J], then wall reactions x, y per polyline [N].
  static constexpr std::size_t kRangeEnergies = 6;
  [[nodiscard]] std::size_t range_stride() const {
    return kRangeEnergies + 2 * static_cast<std::size_t>(w_.polyline_count());
  }
  /// Picks chunk_blocks_ for the current pair list (pair_pass()).
  void choose_pair_chunks();
  /// Chunks of the pair pass for the current list (pair_pass()).
  [[nodiscard]] std::int64_t chunk_count() const;
  /// First particle of range c of the fused particle pass (pair_pass()).
  [[nodiscard]] std::size_t range_start(std::int64_t c) const;
  /// Whether the pair pass runs its chunks on the team, with the particle pass fused.
  [[nodiscard]] bool team_pair_pass() const;
  /// Whether a team of nt runs the pair pass: team_pair_pass(), nt > 1, two chunks a thread.
  [[nodiscard]] bool team_chunks(int nt) const;
  /// Whether the pair pass does the particle pass too, range by range (pair_pass()).
  [[nodiscard]] bool fused_particle_pass() const;
  /// Whether the step's drift can run in the pair pass's region (pair_pass<.., Drift>):
  /// no pass comes between them (pore water, bonds) and no disk sleeps.
  [[nodiscard]] bool team_step_ok() const;
  /// Whether the contact store must be rebuilt before the next force pass.
  [[nodiscard]] bool rebuild_due() const;
  /// Thread t's share of the team pair pass: the chunks [c0, c1), and the particles
  /// [i0, i1) whose particle pass it does; drift() gives them to it too, so a disk's data
  /// stay in one core's cache from step to step.
  struct TeamShare {
    std::int64_t c0 = 0, c1 = 0;
    std::size_t i0 = 0, i1 = 0;
  };
  [[nodiscard]] TeamShare team_share(int t, int nt) const;
  void learn_team_speeds(int nt);
  void plan_team_shares(int nt);
  /// Cache-line hints for range c at a share boundary: for the thread before it, ahead of its
  /// last chunk, and for the range's owner, after the signal (pair_pass()).
  void prefetch_boundary_before(std::int64_t c) const;
  void prefetch_boundary_after(std::int64_t c) const;
  /// Sums of one disk's wall contacts (wall_contacts()).
  struct WallTally {
    double fx = 0.0, fy = 0.0, mz = 0.0;  ///< force [N] and moment [N m] on the disk
    double e_dash = 0.0, e_fric = 0.0, e_roll = 0.0, e_wall = 0.0;  ///< energies [J]
    double my_wfx = 0.0, my_wfy = 0.0;  ///< its wall reaction [N] (sleeping cache)
    std::int32_t my_poly = -1;          ///< its polyline; -2 = more than one
  };
  template <ContactLaw L, bool Rolling, bool E>
  [[gnu::noinline]] void wall_contacts(std::size_t i, WallTally& t, double* wfx, double* wfy);
  void drift();
  template <bool Sleep>
  [[gnu::noinline]] double kick_drift_block(std::int64_t i0, std::int64_t i1);
  void move_walls();
  /// Whether some wall has a velocity.
  [[nodiscard]] bool walls_move() const;
  void bond_pass();
  /// Bonds [k0, k1) of bond_pass(); skipped if all join still disks (still[i] == 2; null: none).
  void bond_block(std::size_t k0, std::size_t k1, const std::uint8_t* still);
  void ensure_pair_outputs();
  void pore_pass();
  [[nodiscard]] bond::Params bond_params(std::uint32_t i, std::uint32_t j) const;
  void remove_failed_bonds();
  /// Removes the bonds k with drop[k] != 0 (no break logged) and clears bonds_.failed.
  void drop_bonds(const std::vector<std::uint8_t>& drop);
  /// anchored_ from anchored_id_ for the current order; throws InputError if an anchored
  /// disk is no longer fixed and at rest.
  void map_anchored();
  /// Removes the pairs of two anchored disks from the current list, in place.
  void drop_anchored_pairs();
  /// Drops the wall candidates of anchored disks while the walls stand still (in place).
  void drop_anchored_walls();
  void build_bond_index();
  void rebuild();
  /// The wall grid for particle centres in [pxmin, pxmax] x [pymin, pymax] [m].
  void build_wall_grid(double pxmin, double pxmax, double pymin, double pymax);
  void sleep_update();
  void sleep_flags();
  void wake(std::size_t i);

  Particles p_;
  Walls w_;
  MaterialTable mat_;
  Settings s_;
  bool rolling_ = false;
  bool attract_ = false;   ///< some pair attracts (arr_f0 > 0)
  double range_ = 0.0;     ///< largest attraction range [m]; extends the list cut-off
  bool pore_ = false;      ///< pore water is set
  PoreWater pw_;
  PhreaticTable pw_table_;  ///< pw_'s surface, its segments worked out (when it has >= 2 vertices)
  double pw_dir_x_ = 0.0, pw_dir_y_ = 0.0;  ///< Fixed seepage: unit direction
  std::vector<double> pore_fx_, pore_fy_;    ///< pore-water force per particle [N]
  std::vector<double> blk_pore_work_, blk_pore_drag_;

  double time_ = 0.0;
  double dt_ = 0.0;
  double dt_crit_ = 0.0;
  double skin_ = 0.0;
  double r_max_ = 0.0;

  PairList pairs_;
  // Scratch of the list build (rebuild()), kept from build to build: no allocation and no
  // page faults per build once the sizes settle.
  std::vector<std::uint32_t> cell_of_, cell_start_, sorted_, old_index_;
  // The compact grid of a sparse box (rebuild()): per line, the first occupied cell across
  // it and the number of its first cell (lines + 1); per thread, the lowest and highest
  // occupied cell of each line among its disks.
  std::vector<std::int64_t> grid_lo_, grid_span_;
  std::vector<std::uint32_t> grid_first_;
  std::vector<std::vector<std::uint32_t>> scan_;  ///< partners per thread, where the list has no room
  std::vector<std::size_t> scan_off_;             ///< threads + 1: each thread's part of the new list
  std::vector<std::uint8_t> scan_spilled_;        ///< per thread: its part outgrew its room
  TeamBarrier build_sync_;                        ///< between the parts of a build (rebuild())
  TeamSignals parts_moved_;                       ///< per thread: its part of the new list moved
  std::vector<std::uint32_t> spare_rows_;  ///< N+1: the previous build's row starts
  std::vector<double> spare_f64_;          ///< an 8-byte per-pair array of the previous build
  WallList wc_;
  /// Scratch of the wall-list build, kept for their capacity: the list before last, and
  /// each thread's rows.
  WallList wc_spare_;
  std::vector<WallList> wall_parts_;
  BondList bonds_;
  std::vector<BondBreak> breaks_;
  /// Anchored disks (anchor()): by id (empty when none), and by current index (N; the
  /// list build maps it after re-ordering).
  std::vector<std::uint8_t> anchored_id_;
  std::vector<std::uint8_t> anchored_;
  double wall_shift_ = 0.0;         ///< largest wall displacement since the last build [m]
  /// Bound on the largest particle displacement since the last build: the sum over steps
  /// of (largest speed x dt) [m]. Conservative, and needs no stored start positions.
  double max_disp_ = 0.0;
  bool needs_rebuild_ = true;
  /// Pair blocks per chunk of the pair pass: no particle is in two chunks of the same
  /// parity (pair_pass()); 0 = no such chunk size, the pass runs on one thread.
  std::int64_t chunk_blocks_ = 0;
  bool forces_ready_ = false;
  bool forces_zeroed_ = false;  ///< drift() zeroed p_.fx, fy, moment for the pair pass
  SearchStats stats_;
  StepClock clock_;  // Settings::time_steps
  void mark_step();  // the start of a step, with Settings::time_steps

  // Wall grid: wall segments binned to cells, rebuilt with the lists.
  double wg_x0_ = 0.0, wg_y0_ = 0.0, wg_h_ = 1.0;
  int wg_nx_ = 0, wg_ny_ = 0;
  std::vector<std::uint32_t> wg_start_;
  std::vector<std::int32_t> wg_seg_;
  /// The grid holds the current walls' candidates for centres in wg_serve_ (x0, x1, y0, y1)
  /// [m]; cleared when a wall moves, on invalidate() and when a state is loaded.
  bool wg_current_ = false;
  std::array<double, 4> wg_serve_{};

  // Dissipated energy accumulated per block of particles, summed in a fixed order so that
  // the totals do not depend on the thread count.
  std::vector<double> blk_dashpot_, blk_friction_, blk_rolling_;  ///< pair pass, per pair block
  std::vector<double> skew_blk_;  ///< the same, by step modulo 3, in the skewed steps (pair_pass())
  // drift()'s blocks of disks, shared out with stealing (team_queue.hpp).
  TeamQueue team_drift_;
  // The team pair pass (pair_pass()): the outputs of each thread's first chunk, kept until
  // the thread before has added its forces on the same disks (4 arrays of a chunk each per
  // thread, without sleeping), and the signal that it has.
  std::vector<double> handoff_buf_;
  TeamSignals handoff_signals_;
  TeamBarrier step_sync_;  ///< between the steps of one region (pair_pass<.., Drift>)
  // Skewed team steps (pair_pass<.., Drift>): per thread, the disks drifted (a count of
  // drifts, with the largest squared speed of each [m^2/s^2]) and the last chunk's forces
  // added (a count of steps); and the state a step changes, copied while it may be undone.
  TeamStamps team_drifted_, team_handed_;
  TeamStamps team_summed_;  ///< thread 0's count of steps whose sums are added (energy on)
  struct StepUndo {
    std::vector<double> ht, hr;        ///< kPairs a thread: pair history
    std::vector<double> vx, vy, w;     ///< kDisks a thread: velocities before the second half kick
    std::vector<double> wht, whr;      ///< kWalls a thread: wall-contact history
    std::vector<std::uint8_t> wtouch;  ///< kWalls a thread: wall contact flags
    // Room per thread: 4 chunks of one 256-pair block (the chunking of the benchmark's
    // scenes), a sixth of each thread's chunks at 5k disks; ~37 kB with rolling resistance.
    // Twice that ran 0.8 % faster at 5k (12 paired runs, within the noise; run 31).
    static constexpr std::size_t kPairs = 1024, kDisks = 512, kWalls = 512;
  };
  StepUndo undo_;
  // Per thread: its work in the last team pair pass and its smoothed time per chunk [s]
  // (team_share(), learn_team_speeds(); timing only, no result depends on them), and the
  // largest speed after its drift (pair_pass<.., Drift>).
  struct alignas(64) TeamWork {
    double seconds = 0.0;
    std::int64_t chunks = 0;
    double v2 = 0.0;  ///< the largest squared speed after its drift [m^2/s^2] (Drift)
  };
  std::vector<TeamWork> team_work_;
  std::vector<double> team_cost_;
  std::vector<std::int64_t> team_first_;  ///< first chunk of each share, and the chunk count
  std::int64_t team_first_nc_ = 0;        ///< for which they were planned (plan_team_shares())
  /// The first disk of each team share (and the disk count) when the list build began;
  /// empty without a plan. The build splits its work between the threads there, so that
  /// each bins, re-orders and lists the disks it has been stepping, which are in its core's
  /// cache, not an equal half of them.
  std::vector<std::size_t> build_split_;
  /// The first disk of thread t's part of a list build on nt threads (build_split_, or an
  /// equal split when it has no plan for nt).
  [[nodiscard]] std::size_t build_first(int t, int nt, std::size_t n) const {
    if (build_split_.size() == static_cast<std::size_t>(nt) + 1 && build_split_.back() == n)
      return build_split_[static_cast<std::size_t>(t)];
    return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
  }
  std::vector<double> range_sums_;  ///< particle pass, per range (range_stride() each)
  Energy dissipated_;
  std::vector<double> wall_fx_, wall_fy_;  ///< per polyline [N]

  // Sleeping (SleepOptions). All empty while sleeping is off.
  std::vector<std::uint8_t> asleep_;     ///< N: 1 = frozen
  std::vector<std::uint32_t> calm_;      ///< N: consecutive steps at rest
  std::vector<std::uint8_t> pair_skip_;  ///< pair blocks: every pair joins two still disks
  std::vector<std::uint8_t> quiet_;      ///< N: asleep, still partners only: particle_pass skips it
  std::vector<double> sleep_wfx_, sleep_wfy_;  ///< N: wall reaction of the disk at its last evaluation [N]
  std::vector<std::int32_t> sleep_wpoly_;      ///< N: its polyline, -1 none, -2 several
  std::uint64_t flags_age_ = 0;          ///< steps since sleep_flags() last ran
  std::vector<std::uint8_t> woke_;       ///< N: scratch, woken this step
  std::size_t sleeping_ = 0;
  bool skip_valid_ = false;  ///< pair_skip_ and quiet_ describe the current lists and states
};

/// Stable time-step limit [s] for the scene: min over particles of sqrt(m/k_tran) and
/// sqrt(I/k_rot), with k_tran = 6 kn_max and k_rot = 6 (ks_max R^2 + kr_max) for the
/// stiffest contact the particle can make (6 = the most contacts an equal disk has).
/// This is PFC2D's estimate with the contact count bounded from above.
double stable_time_step(const Particles& p, const Walls& w, const MaterialTable& mat,
                        ContactLaw law);

}  // namespace runout::core
