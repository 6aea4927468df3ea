#include "maps/validation.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "app/io/atomic_file.hpp"
#include "maps/validation_plots.hpp"
#include "profiles/crs_name.hpp"

namespace runout::maps {

// ---------------------------------------------------------------------------------------
// Formulas

Scores scores(const Confusion& c) {
  if (c.tp + c.fn <= 0)
    throw ValidationError("confusion matrix: TP + FN = 0 (no observed cell), the scores are "
                          "undefined; the observed polygon must cover at least one assessed "
                          "cell centre");
  if (c.fp + c.tn <= 0)
    throw ValidationError("confusion matrix: FP + TN = 0 (no cell outside the observed "
                          "extent), FPR is undefined; use a larger TN domain");
  const double tp = static_cast<double>(c.tp), fp = static_cast<double>(c.fp),
               fn = static_cast<double>(c.fn), tn = static_cast<double>(c.tn);
  Scores s;
  s.tpr = tp / (tp + fn);
  s.fpr = fp / (fp + tn);
  s.csi = tp / (tp + fp + fn);
  s.hss = 2.0 * (tp * tn - fp * fn) / ((tp + fn) * (fn + tn) + (tp + fp) * (fp + tn));
  s.auroc = 0.5 * (1.0 + s.tpr - s.fpr);
  s.d2pc = std::sqrt((1.0 - s.tpr) * (1.0 - s.tpr) + s.fpr * s.fpr);
  s.foc = (tp + fp) / (tp + fn);
  return s;
}

TnRule parse_tn_rule(const std::string& s) {
  if (s == "ravaflow") return TnRule::RAvaflow;
  if (s == "buffer") return TnRule::Buffer;
  if (s == "grid") return TnRule::Grid;
  throw ValidationError("true-negative rule '" + s +
                        "': valid are 'ravaflow' (TN = 5(TP+FN) - FP), 'buffer' (cells within "
                        "--tn-buffer metres of either extent) and 'grid' (every assessed cell)");
}

std::string to_string(TnRule r) {
  switch (r) {
    case TnRule::RAvaflow: return "ravaflow";
    case TnRule::Buffer: return "buffer";
    case TnRule::Grid: return "grid";
  }
  return "?";
}

Confusion count_confusion(const std::vector<std::uint8_t>& sim, const std::vector<std::uint8_t>& obs,
                          const std::vector<std::uint8_t>& assessed, TnRule rule, double buffer_m,
                          const std::vector<double>* dist_m, std::vector<std::uint8_t>* classes) {
  const std::size_t n = sim.size();
  if (obs.size() != n || assessed.size() != n || (dist_m && dist_m->size() != n))
    throw ValidationError("count_confusion: cell arrays differ in size");
  if (rule == TnRule::Buffer && !dist_m)
    throw ValidationError("count_confusion: the buffer rule needs the distance per cell");
  Confusion c;
  if (classes) classes->assign(n, kNotAssessed);
  for (std::size_t i = 0; i < n; ++i) {
    if (!assessed[i]) continue;
    std::uint8_t k;
    if (sim[i] && obs[i]) {
      ++c.tp;
      k = kTp;
    } else if (sim[i]) {
      ++c.fp;
      k = kFp;
    } else if (obs[i]) {
      ++c.fn;
      k = kFn;
    } else if (rule == TnRule::Grid || (rule == TnRule::Buffer && (*dist_m)[i] <= buffer_m)) {
      ++c.tn;
      k = kTn;
    } else {
      k = kOutside;
    }
    if (classes) (*classes)[i] = k;
  }
  if (rule == TnRule::RAvaflow) {
    // r.avaflow (Mergili et al. 2017): TN = 5 (TP + FN) - FP, a domain five times the
    // observed area, independent of the grid's extent.
    c.tn = 5 * (c.tp + c.fn) - c.fp;
    if (c.tn < 0)
      throw ValidationError(
          "true negatives by the r.avaflow rule TN = 5(TP+FN) - FP = " + std::to_string(c.tn) +
          " < 0 (TP = " + std::to_string(c.tp) + ", FN = " + std::to_string(c.fn) +
          ", FP = " + std::to_string(c.fp) +
          "): the simulated extent is more than five times the observed one; use "
          "--tn-rule buffer or grid");
  }
  return c;
}

DepthStats depth_stats(const std::vector<double>& sim, const std::vector<double>& obs) {
  if (sim.size() != obs.size())
    throw ValidationError("depth_stats: " + std::to_string(sim.size()) + " simulated and " +
                          std::to_string(obs.size()) + " observed depths");
  if (sim.empty()) throw ValidationError("depth_stats: no survey points");
  DepthStats d;
  d.n = static_cast<int>(sim.size());
  double s = 0, a = 0, q = 0;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const double e = sim[i] - obs[i];
    s += e;
    a += std::abs(e);
    q += e * e;
  }
  d.bias_m = s / d.n;
  d.mae_m = a / d.n;
  d.rmse_m = std::sqrt(q / d.n);
  return d;
}

std::optional<bool> PointResult::within_range() const {
  if (!observed_min_m || !observed_max_m) return std::nullopt;
  return simulated_m >= *observed_min_m && simulated_m <= *observed_max_m;
}

// ---------------------------------------------------------------------------------------
// Reading

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

using profiles::crs_name;

struct Raster {
  std::string path;
  double gt[6] = {};
  int nx = 0, ny = 0;
  OGRSpatialReference srs;
  std::vector<double> v;
  bool has_nodata = false;
  double nodata = 0;

  [[nodiscard]] bool assessed(std::size_t i) const {
    const double x = v[i];
    if (std::isnan(x)) return false;
    return !(has_nodata && x == nodata);
  }
  [[nodiscard]] double x_min() const { return gt[0]; }
  [[nodiscard]] double x_max() const { return gt[0] + nx * gt[1]; }
  [[nodiscard]] double y_max() const { return gt[3]; }
  [[nodiscard]] double y_min() const { return gt[3] + ny * gt[5]; }
  [[nodiscard]] std::string extent() const {
    return "x " + num(x_min()) + " .. " + num(x_max()) + ", y " + num(y_min()) + " .. " +
           num(y_max()) + " (" + crs_name(srs) + ")";
  }
  // The cell holding (x, y); false when outside.
  bool cell(double x, double y, int& col, int& row) const {
    const double fc = (x - gt[0]) / gt[1], fr = (y - gt[3]) / gt[5];
    if (!(fc >= 0 && fc < nx && fr >= 0 && fr < ny)) return false;
    col = static_cast<int>(fc);
    row = static_cast<int>(fr);
    return true;
  }
};

Raster read_raster(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw ValidationError(path.string() +
                          ": raster not found (the folder should be one written by 'runout map')");
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw ValidationError(path.string() + ": cannot open as a GDAL raster");
  Raster r;
  r.path = path.string();
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (!srs || srs->IsEmpty())
    throw ValidationError(path.string() +
                          ": the raster has no coordinate reference system; a map raster must "
                          "carry one (scores need the field data in the raster's CRS)");
  r.srs = *srs;
  r.srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  if (ds->GetGeoTransform(r.gt) != CE_None)
    throw ValidationError(path.string() + ": the raster has no geotransform");
  if (r.gt[2] != 0.0 || r.gt[4] != 0.0 || r.gt[1] <= 0.0 || r.gt[5] >= 0.0)
    throw ValidationError(path.string() + ": geotransform [" + num(r.gt[0]) + ", " + num(r.gt[1]) +
                          ", " + num(r.gt[2]) + ", " + num(r.gt[3]) + ", " + num(r.gt[4]) + ", " +
                          num(r.gt[5]) + "] is not north-up (valid: no rotation terms, positive "
                          "pixel width, negative pixel height)");
  if (!srs->IsProjected() || std::abs(srs->GetLinearUnits() - 1.0) > 1e-9)
    throw ValidationError(path.string() + ": CRS " + crs_name(*srs) +
                          " is not projected in metres; validation counts cells and metres");
  r.nx = ds->GetRasterXSize();
  r.ny = ds->GetRasterYSize();
  if (ds->GetRasterCount() < 1) throw ValidationError(path.string() + ": the raster has no band");
  GDALRasterBand* b = ds->GetRasterBand(1);
  int has = 0;
  r.nodata = b->GetNoDataValue(&has);
  r.has_nodata = has != 0;
  r.v.resize(static_cast<std::size_t>(r.nx) * r.ny);
  if (b->RasterIO(GF_Read, 0, 0, r.nx, r.ny, r.v.data(), r.nx, r.ny, GDT_Float64, 0, 0) != CE_None)
    throw ValidationError(path.string() + ": cannot read band 1");
  return r;
}

void require_aligned(const Raster& a, const Raster& b) {
  const double tol = 1e-6 * std::abs(a.gt[1]);
  bool same = a.nx == b.nx && a.ny == b.ny && a.srs.IsSame(&b.srs);
  for (int k = 0; k < 6 && same; ++k) same = std::abs(a.gt[k] - b.gt[k]) <= tol;
  if (!same)
    throw ValidationError(
        "grids do not align: " + a.path + " is " + std::to_string(a.nx) + " x " +
        std::to_string(a.ny) + " cells of " + num(a.gt[1]) + " m at " + a.extent() + ", " +
        b.path + " is " + std::to_string(b.nx) + " x " + std::to_string(b.ny) + " cells of " +
        num(b.gt[1]) + " m at " + b.extent() +
        "; the rasters of one run must share grid, extent and CRS");
}

struct CtDeleter {
  void operator()(OGRCoordinateTransformation* ct) const { OGRCoordinateTransformation::DestroyCT(ct); }
};

struct FieldPoint {
  PointResult p;
};
struct FieldPolygon {
  std::string kind, layer, label;
  std::int64_t fid = 0;
  std::unique_ptr<OGRGeometry> geom;  // in the raster CRS
};
struct FieldLine {
  RunoutResult r;
  std::unique_ptr<OGRLineString> line;  // in the raster CRS
};
struct FieldData {
  std::vector<PointResult> points;
  std::vector<FieldPolygon> polygons;
  std::vector<FieldLine> lines;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string feature_tag(const std::string& file, const std::string& layer, std::int64_t fid) {
  return file + ", layer '" + layer + "', feature " + std::to_string(fid);
}

// The field's index; a Shapefile (DBF) keeps only the first 10 characters of a name
// (depth_min_m -> depth_min_), so that spelling is accepted too. -1 if neither is there.
int field_index(OGRFeature& f, const char* name) {
  const int i = f.GetFieldIndex(name);
  if (i >= 0 || std::string(name).size() <= 10) return i;
  return f.GetFieldIndex(std::string(name).substr(0, 10).c_str());
}

std::optional<double> number_field(OGRFeature& f, const char* name, const std::string& tag,
                                   bool required) {
  const int i = field_index(f, name);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) {
    if (required) throw ValidationError(tag + ": field '" + name + "' is missing or null");
    return std::nullopt;
  }
  const OGRFieldType t = f.GetFieldDefnRef(i)->GetType();
  if (t != OFTReal && t != OFTInteger && t != OFTInteger64)
    throw ValidationError(tag + ": field '" + name + "' = '" + f.GetFieldAsString(i) +
                          "' is not numeric (valid: a number of metres)");
  const double v = f.GetFieldAsDouble(i);
  if (!std::isfinite(v) || v < 0)
    throw ValidationError(tag + ": field '" + name + "' = " + num(v) +
                          " (valid: a finite depth or length >= 0 m)");
  return v;
}

std::string string_field(OGRFeature& f, const char* name) {
  const int i = field_index(f, name);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) return {};
  return f.GetFieldAsString(i);
}

FieldData read_field(const std::filesystem::path& file, const Raster& raster,
                     std::vector<std::string>& notes) {
  const std::string fs = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw ValidationError(fs + ": field file not found");
  GDALDatasetUniquePtr ds(GDALDataset::Open(fs.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) throw ValidationError(fs + ": cannot open as an OGR vector file");
  FieldData fd;
  std::int64_t features = 0;
  for (OGRLayer* layer : ds->GetLayers()) {
    const std::string lname = layer->GetName();
    const OGRSpatialReference* lsrs = layer->GetSpatialRef();
    std::unique_ptr<OGRCoordinateTransformation, CtDeleter> ct;
    layer->ResetReading();
    const std::int64_t count = layer->GetFeatureCount();
    if (count == 0) {
      notes.push_back(fs + ", layer '" + lname + "': no features, skipped");
      continue;
    }
    // GeoPackage stores "no CRS" as srs_id 0 / -1, read back as an "Undefined geographic
    // SRS" / "Undefined Cartesian SRS" without authority: no CRS either.
    const bool undefined = lsrs && !lsrs->GetAuthorityCode(nullptr) && lsrs->GetName() &&
                           std::string(lsrs->GetName()).rfind("Undefined", 0) == 0;
    if (!lsrs || lsrs->IsEmpty() || undefined)
      throw ValidationError(fs + ", layer '" + lname +
                            "': no coordinate reference system; the field data must say what "
                            "CRS it is in (the rasters are in " + crs_name(raster.srs) + ")");
    OGRSpatialReference from(*lsrs);
    from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (!from.IsSame(&raster.srs)) {
      ct.reset(OGRCreateCoordinateTransformation(&from, &raster.srs));
      if (!ct)
        throw ValidationError(fs + ", layer '" + lname + "': no transformation from " +
                              crs_name(from) + " to the rasters' " + crs_name(raster.srs));
      notes.push_back(fs + ", layer '" + lname + "': reprojected from " + crs_name(from) +
                      " to the rasters' " + crs_name(raster.srs));
    }
    int n_pts = 0, n_poly = 0, n_lines = 0, n_unused = 0;
    for (auto& f : *layer) {
      ++features;
      const std::int64_t fid = f->GetFID();
      const std::string tag = feature_tag(fs, lname, fid);
      const OGRGeometry* g0 = f->GetGeometryRef();
      if (!g0 || g0->IsEmpty()) throw ValidationError(tag + ": no geometry (empty or null)");
      if (!g0->IsValid())
        throw ValidationError(tag + ": invalid " + std::string(g0->getGeometryName()) +
                              " geometry (self-intersecting or degenerate; valid: an OGC-valid "
                              "geometry, e.g. repaired with ogr2ogr -makevalid)");
      std::unique_ptr<OGRGeometry> g(g0->clone());
      if (ct && g->transform(ct.get()) != OGRERR_NONE)
        throw ValidationError(tag + ": cannot reproject from " + crs_name(from) + " to " +
                              crs_name(raster.srs));
      const OGRwkbGeometryType t = wkbFlatten(g->getGeometryType());
      if (t == wkbPoint) {
        const auto* pt = g->toPoint();
        PointResult p;
        p.layer = lname;
        p.fid = fid;
        p.name = string_field(*f, "name");
        if (p.name.empty()) p.name = "fid " + std::to_string(fid);
        p.x = pt->getX();
        p.y = pt->getY();
        p.observed_m = *number_field(*f, "depth_m", tag, true);
        p.observed_min_m = number_field(*f, "depth_min_m", tag, false);
        p.observed_max_m = number_field(*f, "depth_max_m", tag, false);
        if (p.observed_min_m.has_value() != p.observed_max_m.has_value() ||
            (p.observed_min_m && (*p.observed_min_m > p.observed_m || *p.observed_max_m < p.observed_m)))
          throw ValidationError(tag + ": observed range depth_min_m .. depth_max_m = " +
                                (p.observed_min_m ? num(*p.observed_min_m) : "null") + " .. " +
                                (p.observed_max_m ? num(*p.observed_max_m) : "null") +
                                " (valid: both given, min <= depth_m = " + num(p.observed_m) +
                                " <= max, or neither)");
        p.source = string_field(*f, "source");
        if (!raster.cell(p.x, p.y, p.col, p.row))
          throw ValidationError(tag + ": survey point at x = " + num(p.x) + ", y = " + num(p.y) +
                                " lies outside the raster " + raster.path + " (" +
                                raster.extent() + ")");
        fd.points.push_back(std::move(p));
        ++n_pts;
      } else if (t == wkbPolygon || t == wkbMultiPolygon) {
        FieldPolygon q;
        q.layer = lname;
        q.fid = fid;
        q.label = string_field(*f, "label");
        std::string kind = lower(string_field(*f, "kind"));
        if (kind.empty()) kind = lower(lname);
        if (kind != "deposit" && kind != "impact")
          throw ValidationError(tag + ": observed extent of unknown kind '" + kind +
                                "' (valid: a 'kind' field 'deposit' or 'impact', or a layer "
                                "named 'deposit' or 'impact')");
        q.kind = kind;
        OGREnvelope e;
        g->getEnvelope(&e);
        if (e.MinX < raster.x_min() || e.MaxX > raster.x_max() || e.MinY < raster.y_min() ||
            e.MaxY > raster.y_max())
          throw ValidationError(tag + ": observed " + kind + " polygon (x " + num(e.MinX) +
                                " .. " + num(e.MaxX) + ", y " + num(e.MinY) + " .. " +
                                num(e.MaxY) + ") extends outside the raster " + raster.path +
                                " (" + raster.extent() + ")");
        q.geom = std::move(g);
        fd.polygons.push_back(std::move(q));
        ++n_poly;
      } else if (t == wkbLineString) {
        if (f->GetFieldIndex("runout_m") < 0) {
          ++n_unused;
          continue;
        }
        FieldLine l;
        l.r.layer = lname;
        l.r.fid = fid;
        l.r.name = string_field(*f, "name");
        if (l.r.name.empty()) l.r.name = "fid " + std::to_string(fid);
        l.r.observed_m = *number_field(*f, "runout_m", tag, true);
        if (l.r.observed_m <= 0)
          throw ValidationError(tag + ": runout_m = 0 (valid: an observed runout length > 0 m)");
        l.r.kind = lower(string_field(*f, "kind"));
        if (l.r.kind.empty()) l.r.kind = "deposit";
        if (l.r.kind != "deposit" && l.r.kind != "impact")
          throw ValidationError(tag + ": kind '" + l.r.kind + "' (valid: 'deposit' or 'impact')");
        l.line.reset(g.release()->toLineString());
        fd.lines.push_back(std::move(l));
        ++n_lines;
      } else {
        throw ValidationError(tag + ": geometry type " + std::string(g->getGeometryName()) +
                              " (valid: POINT survey points, POLYGON/MULTIPOLYGON observed "
                              "extents, LINESTRING transects with runout_m)");
      }
    }
    notes.push_back(fs + ", layer '" + lname + "': " + std::to_string(n_pts) +
                    " survey point(s), " + std::to_string(n_poly) + " extent polygon(s), " +
                    std::to_string(n_lines) + " runout line(s)" +
                    (n_unused ? ", " + std::to_string(n_unused) + " line(s) without runout_m ignored"
                              : std::string()));
  }
  if (features == 0) throw ValidationError(fs + ": the field file holds no features");
  if (fd.points.empty() && fd.polygons.empty() && fd.lines.empty())
    throw ValidationError(fs + ": no survey point (POINT with depth_m), observed extent "
                          "(POLYGON with kind) or runout line (LINESTRING with runout_m)");
  return fd;
}

// A MEM raster on `r`'s grid, one band of `type`.
GDALDatasetUniquePtr mem_like(const Raster& r, GDALDataType type, int bands = 1) {
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (!mem) throw ValidationError("GDAL has no MEM driver");
  GDALDatasetUniquePtr ds(mem->Create("", r.nx, r.ny, bands, type, nullptr));
  if (!ds) throw ValidationError("cannot create an in-memory raster");
  double gt[6];
  std::copy(r.gt, r.gt + 6, gt);
  ds->SetGeoTransform(gt);
  ds->SetSpatialRef(&r.srs);
  return ds;
}

ExtentResult compare_extent(const std::string& kind, const Raster& r,
                            const std::vector<const FieldPolygon*>& polys,
                            const ValidationOptions& opt, std::vector<std::string>& notes) {
  ExtentResult e;
  e.kind = kind;
  e.raster = r.path;
  e.threshold_m = kind == "deposit" ? opt.deposit_threshold_m : opt.impact_threshold_m;
  e.cell_x_m = r.gt[1];
  e.cell_y_m = -r.gt[5];
  e.nx = r.nx;
  e.ny = r.ny;
  std::copy(r.gt, r.gt + 6, e.gt);
  e.tn_rule = opt.tn_rule;
  e.tn_buffer_m = opt.tn_buffer_m;

  // Observed cells: centre inside a polygon (GDAL's default rasterisation rule).
  auto obs_ds = mem_like(r, GDT_Byte);
  std::vector<OGRGeometryH> geoms;
  for (const auto* p : polys) {
    geoms.push_back(OGRGeometry::ToHandle(p->geom.get()));
    e.polygons.push_back(p->layer + " fid " + std::to_string(p->fid) +
                         (p->label.empty() ? std::string() : " (" + p->label + ")"));
  }
  int band = 1;
  std::vector<double> burn(geoms.size(), 1.0);
  if (GDALRasterizeGeometries(GDALDataset::ToHandle(obs_ds.get()), 1, &band,
                              static_cast<int>(geoms.size()), geoms.data(), nullptr, nullptr,
                              burn.data(), nullptr, nullptr, nullptr) != CE_None)
    throw ValidationError("cannot rasterise the observed " + kind + " polygons");
  const std::size_t n = r.v.size();
  std::vector<std::uint8_t> obs(n), sim(n), assessed(n);
  if (obs_ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, r.nx, r.ny, obs.data(), r.nx, r.ny,
                                         GDT_Byte, 0, 0) != CE_None)
    throw ValidationError("cannot read the rasterised observed " + kind + " extent");
  std::int64_t n_obs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    assessed[i] = r.assessed(i) ? 1 : 0;
    sim[i] = assessed[i] && r.v[i] >= e.threshold_m ? 1 : 0;
    if (obs[i]) {
      ++n_obs;
      if (!assessed[i]) ++e.observed_cells_not_assessed;
    }
  }
  if (n_obs == 0)
    throw ValidationError("observed " + kind + " extent covers no cell centre of " + r.path +
                          " (cells of " + num(e.cell_x_m) + " m); a polygon must be larger than a cell");
  if (e.observed_cells_not_assessed == n_obs)
    throw ValidationError("observed " + kind + " extent: all " + std::to_string(n_obs) +
                          " cells it covers are nodata (not assessed) in " + r.path);
  if (e.observed_cells_not_assessed > 0)
    notes.push_back("observed " + kind + " extent: " + std::to_string(e.observed_cells_not_assessed) +
                    " of its " + std::to_string(n_obs) + " cells are not assessed (nodata) in " +
                    r.path + " and are left out of the scores");

  std::vector<double> dist;
  if (opt.tn_rule == TnRule::Buffer) {
    // Distance of each cell centre to the nearest simulated or observed cell centre [m].
    auto src = mem_like(r, GDT_Byte, 1);
    std::vector<std::uint8_t> any(n);
    for (std::size_t i = 0; i < n; ++i) any[i] = (sim[i] || (obs[i] && assessed[i])) ? 1 : 0;
    if (src->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, r.nx, r.ny, any.data(), r.nx, r.ny,
                                        GDT_Byte, 0, 0) != CE_None)
      throw ValidationError("cannot fill the buffer source raster");
    auto dst = mem_like(r, GDT_Float64, 1);
    char** o = nullptr;
    o = CSLSetNameValue(o, "VALUES", "1");
    o = CSLSetNameValue(o, "DISTUNITS", "GEO");
    const CPLErr err = GDALComputeProximity(GDALRasterBand::ToHandle(src->GetRasterBand(1)),
                                            GDALRasterBand::ToHandle(dst->GetRasterBand(1)), o,
                                            nullptr, nullptr);
    CSLDestroy(o);
    if (err != CE_None) throw ValidationError("cannot compute the TN buffer distances");
    dist.resize(n);
    if (dst->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, r.nx, r.ny, dist.data(), r.nx, r.ny,
                                        GDT_Float64, 0, 0) != CE_None)
      throw ValidationError("cannot read the TN buffer distances");
  }
  e.confusion = count_confusion(sim, obs, assessed, opt.tn_rule, opt.tn_buffer_m,
                                opt.tn_rule == TnRule::Buffer ? &dist : nullptr, &e.classes);
  e.scores = scores(e.confusion);
  return e;
}

void sample_runout(FieldLine& l, const Raster& r, double threshold_m, std::vector<std::string>& notes,
                   const std::string& file) {
  l.r.threshold_m = threshold_m;
  const double step = 0.5 * std::min(r.gt[1], -r.gt[5]);
  const int nv = l.line->getNumPoints();
  double s0 = 0, farthest = 0;
  int not_assessed = 0;
  for (int k = 0; k + 1 < nv; ++k) {
    const double x0 = l.line->getX(k), y0 = l.line->getY(k);
    const double x1 = l.line->getX(k + 1), y1 = l.line->getY(k + 1);
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int m = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int j = (k == 0 ? 0 : 1); j <= m; ++j) {
      const double t = static_cast<double>(j) / m;
      const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
      int col = 0, row = 0;
      if (!r.cell(x, y, col, row))
        throw ValidationError(feature_tag(file, l.r.layer, l.r.fid) + ": runout line leaves the raster " +
                              r.path + " at x = " + num(x) + ", y = " + num(y) + " (" +
                              r.extent() + ")");
      const std::size_t i = static_cast<std::size_t>(row) * r.nx + col;
      if (!r.assessed(i))
        ++not_assessed;
      else if (r.v[i] >= threshold_m)
        farthest = s0 + t * len;
    }
    s0 += len;
  }
  l.r.simulated_m = farthest;
  if (not_assessed)
    notes.push_back("runout line '" + l.r.name + "': " + std::to_string(not_assessed) +
                    " sample(s) along it are not assessed (nodata) in " + r.path);
}

}  // namespace

ValidationReport validate(const std::filesystem::path& run_dir,
                          const std::filesystem::path& field_file, const ValidationOptions& opt) {
  GDALAllRegister();
  if (!(opt.deposit_threshold_m > 0) || !(opt.impact_threshold_m > 0))
    throw ValidationError("thresholds must be > 0 m (a threshold of 0 counts every assessed "
                          "cell, reached or not, as simulated)");
  if (opt.tn_rule == TnRule::Buffer && !(opt.tn_buffer_m > 0))
    throw ValidationError("--tn-buffer = " + num(opt.tn_buffer_m) + " m (valid: > 0 m)");
  std::error_code ec;
  if (!std::filesystem::is_directory(run_dir, ec))
    throw ValidationError(run_dir.string() + ": not a folder (give the output folder of 'runout map')");
  ValidationReport rep;
  rep.run_dir = run_dir.string();
  rep.field_file = field_file.string();
  rep.options = opt;

  // The deposit raster is the reference grid; the impact raster is read when present and
  // must align with it.
  const auto dep_path = run_dir / opt.deposit_raster, imp_path = run_dir / opt.impact_raster;
  std::optional<Raster> dep, imp;
  if (std::filesystem::exists(dep_path, ec)) dep = read_raster(dep_path);
  if (std::filesystem::exists(imp_path, ec)) imp = read_raster(imp_path);
  if (!dep && !imp)
    throw ValidationError(run_dir.string() + ": neither " + opt.deposit_raster + " nor " +
                          opt.impact_raster + " found (the folder should be one written by "
                          "'runout map')");
  if (dep && imp) require_aligned(*dep, *imp);
  const Raster& ref = dep ? *dep : *imp;
  rep.raster_crs = crs_name(ref.srs);
  const auto need = [&](const std::string& kind) -> const Raster& {
    if (kind == "deposit") {
      if (!dep) throw ValidationError(dep_path.string() + ": not found; needed for the deposit comparison");
      return *dep;
    }
    if (!imp) throw ValidationError(imp_path.string() + ": not found; needed for the impact comparison");
    return *imp;
  };

  FieldData fd = read_field(field_file, ref, rep.notes);

  if (!fd.points.empty()) {
    const Raster& r = need("deposit");
    std::vector<double> sim, obs;
    for (auto& p : fd.points) {
      const std::size_t i = static_cast<std::size_t>(p.row) * r.nx + p.col;
      if (!r.assessed(i))
        throw ValidationError(feature_tag(rep.field_file, p.layer, p.fid) + ": survey point '" +
                              p.name + "' at x = " + num(p.x) + ", y = " + num(p.y) +
                              " falls on a not-assessed (nodata) cell (column " +
                              std::to_string(p.col) + ", row " + std::to_string(p.row) + ") of " +
                              r.path);
      p.simulated_m = r.v[i];
      sim.push_back(p.simulated_m);
      obs.push_back(p.observed_m);
    }
    rep.depth = depth_stats(sim, obs);
    rep.points = std::move(fd.points);
  }
  for (const std::string kind : {"deposit", "impact"}) {
    std::vector<const FieldPolygon*> ps;
    for (const auto& q : fd.polygons)
      if (q.kind == kind) ps.push_back(&q);
    if (ps.empty()) continue;
    rep.extents.push_back(compare_extent(kind, need(kind), ps, opt, rep.notes));
  }
  for (auto& l : fd.lines) {
    sample_runout(l, need(l.r.kind),
                  l.r.kind == "deposit" ? opt.deposit_threshold_m : opt.impact_threshold_m,
                  rep.notes, rep.field_file);
    rep.runouts.push_back(l.r);
  }
  return rep;
}

// ---------------------------------------------------------------------------------------
// Reports

namespace {

std::string tn_rule_text(TnRule r, double buffer_m) {
  switch (r) {
    case TnRule::RAvaflow: return "TN = 5(TP+FN) - FP (r.avaflow)";
    case TnRule::Buffer:
      return "TN = assessed cells neither simulated nor observed within " + num(buffer_m) +
             " m of either extent";
    case TnRule::Grid: return "TN = every assessed cell neither simulated nor observed";
  }
  return "?";
}

std::string f3(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

nlohmann::json to_json(const ValidationReport& r) {
  using nlohmann::json;
  json j;
  j["run_dir"] = r.run_dir;
  j["field_file"] = r.field_file;
  j["raster_crs"] = r.raster_crs;
  j["notes"] = r.notes;
  j["depth_convention"] = "as stored in the run's rasters (see their metadata)";
  if (r.depth) {
    json d;
    d["raster"] = r.options.deposit_raster;
    d["sampling"] = "value of the raster cell holding the point (no interpolation)";
    d["n"] = r.depth->n;
    d["bias_m"] = r.depth->bias_m;
    d["mae_m"] = r.depth->mae_m;
    d["rmse_m"] = r.depth->rmse_m;
    json pts = json::array();
    for (const auto& p : r.points) {
      json q{{"layer", p.layer}, {"fid", p.fid}, {"name", p.name}, {"x", p.x}, {"y", p.y},
             {"col", p.col}, {"row", p.row}, {"observed_m", p.observed_m},
             {"simulated_m", p.simulated_m}, {"error_m", p.error_m()}, {"source", p.source}};
      if (p.observed_min_m) {
        q["observed_range_m"] = {*p.observed_min_m, *p.observed_max_m};
        q["within_range"] = *p.within_range();
      }
      pts.push_back(q);
    }
    d["points"] = pts;
    j["depth"] = d;
  }
  json ex = json::array();
  for (const auto& e : r.extents) {
    json q;
    q["kind"] = e.kind;
    q["raster"] = e.raster;
    q["threshold_m"] = e.threshold_m;
    q["simulated_rule"] = (e.kind == "deposit" ? std::string("deposit depth >= ")
                                               : std::string("max flow height >= ")) +
                          num(e.threshold_m) + " m";
    q["observed_rule"] = "cell centre inside an observed polygon";
    q["grid"] = {{"cell_x_m", e.cell_x_m}, {"cell_y_m", e.cell_y_m}, {"nx", e.nx}, {"ny", e.ny},
                 {"geotransform", std::vector<double>(e.gt, e.gt + 6)}};
    q["tn_rule"] = to_string(e.tn_rule);
    q["tn_rule_text"] = tn_rule_text(e.tn_rule, e.tn_buffer_m);
    if (e.tn_rule == TnRule::Buffer) q["tn_buffer_m"] = e.tn_buffer_m;
    q["polygons"] = e.polygons;
    q["observed_cells_not_assessed"] = e.observed_cells_not_assessed;
    q["confusion"] = {{"tp", e.confusion.tp}, {"fp", e.confusion.fp}, {"fn", e.confusion.fn},
                      {"tn", e.confusion.tn}};
    q["scores"] = {{"tpr", e.scores.tpr},     {"fpr", e.scores.fpr},   {"csi", e.scores.csi},
                   {"hss", e.scores.hss},     {"auroc", e.scores.auroc}, {"d2pc", e.scores.d2pc},
                   {"foc", e.scores.foc}};
    ex.push_back(q);
  }
  j["extents"] = ex;
  json ro = json::array();
  for (const auto& l : r.runouts)
    ro.push_back({{"layer", l.layer}, {"fid", l.fid}, {"name", l.name}, {"kind", l.kind},
                  {"threshold_m", l.threshold_m}, {"observed_m", l.observed_m},
                  {"simulated_m", l.simulated_m}, {"dl_m", l.dl_m()}, {"rl", l.rl()}});
  j["runout"] = ro;
  return j;
}

std::string to_markdown(const ValidationReport& r) {
  std::ostringstream m;
  m << "# Validation of " << r.run_dir << "\n\n";
  m << "Field data: `" << r.field_file << "`; rasters in " << r.raster_crs << ".\n\n";
  if (!r.notes.empty()) {
    m << "Notes:\n\n";
    for (const auto& n : r.notes) m << "- " << n << "\n";
    m << "\n";
  }
  if (r.depth) {
    m << "## Deposit depth at survey points\n\n";
    m << "Simulated = value of the `" << r.options.deposit_raster
      << "` cell holding the point (no interpolation). Error = simulated - observed.\n\n";
    m << "| n | bias [m] | MAE [m] | RMSE [m] |\n|---|---|---|---|\n";
    m << "| " << r.depth->n << " | " << f3(r.depth->bias_m) << " | " << f3(r.depth->mae_m) << " | "
      << f3(r.depth->rmse_m) << " |\n\n";
    m << "| point | x | y | observed [m] | observed range [m] | simulated [m] | error [m] | in range | source |\n";
    m << "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : r.points) {
      m << "| " << p.name << " | " << f3(p.x) << " | " << f3(p.y) << " | " << f3(p.observed_m)
        << " | "
        << (p.observed_min_m ? f3(*p.observed_min_m) + " - " + f3(*p.observed_max_m) : std::string("-"))
        << " | " << f3(p.simulated_m) << " | " << f3(p.error_m()) << " | "
        << (p.within_range() ? (*p.within_range() ? "yes" : "no") : "-") << " | " << p.source
        << " |\n";
    }
    m << "\n";
  }
  for (const auto& e : r.extents) {
    m << "## Extent: " << e.kind << "\n\n";
    m << "Simulated: `" << e.raster << "` " << (e.kind == "deposit" ? "deposit depth" : "max flow height")
      << " >= " << num(e.threshold_m) << " m. Observed: cell centre inside "
      << e.polygons.size() << " polygon(s). Grid: " << e.nx << " x " << e.ny << " cells of "
      << num(e.cell_x_m) << " x " << num(e.cell_y_m) << " m. True negatives: "
      << tn_rule_text(e.tn_rule, e.tn_buffer_m) << ".";
    if (e.observed_cells_not_assessed)
      m << " " << e.observed_cells_not_assessed << " observed cells not assessed, left out.";
    m << "\n\n| TP | FP | FN | TN | CSI | HSS | AUROC | D2PC | FoC |\n|---|---|---|---|---|---|---|---|---|\n";
    m << "| " << e.confusion.tp << " | " << e.confusion.fp << " | " << e.confusion.fn << " | "
      << e.confusion.tn << " | " << f3(e.scores.csi) << " | " << f3(e.scores.hss) << " | "
      << f3(e.scores.auroc) << " | " << f3(e.scores.d2pc) << " | " << f3(e.scores.foc) << " |\n\n";
  }
  if (!r.runouts.empty()) {
    m << "## Runout length along lines\n\n"
         "L from each line's first vertex; L_sim = farthest sample at or above the threshold; "
         "dL = L_sim - L_obs, rL = L_sim/L_obs - 1.\n\n";
    m << "| line | raster | threshold [m] | L_obs [m] | L_sim [m] | dL [m] | rL |\n|---|---|---|---|---|---|---|\n";
    for (const auto& l : r.runouts)
      m << "| " << l.name << " | " << l.kind << " | " << num(l.threshold_m) << " | " << f3(l.observed_m)
        << " | " << f3(l.simulated_m) << " | " << f3(l.dl_m()) << " | " << f3(l.rl()) << " |\n";
    m << "\n";
  }
  return m.str();
}

std::vector<std::filesystem::path> write_validation(const std::filesystem::path& dir,
                                                    const ValidationReport& r) {
  std::vector<std::filesystem::path> out;
  const auto text = [&](const std::filesystem::path& p, const std::string& s) {
    io::write_via_temporary(p, [&](const std::string& tmp) {
      std::ofstream f(tmp, std::ios::binary);
      f << s;
      f.close();
      if (!f) throw ValidationError(p.string() + ": cannot write (disk full or no permission?)");
    });
    out.push_back(p);
  };
  text(dir / "validation.json", to_json(r).dump(2) + "\n");
  text(dir / "validation.md", to_markdown(r));
  if (!r.points.empty()) {
    const auto p = dir / "validation_depth.png";
    write_depth_scatter_png(p, r);
    out.push_back(p);
  }
  for (const auto& e : r.extents) {
    const auto p = dir / ("validation_" + e.kind + ".png");
    write_confusion_png(p, e);
    out.push_back(p);
  }
  return out;
}

}  // namespace runout::maps
