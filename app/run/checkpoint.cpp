#include "app/run/checkpoint.hpp"

#include "app/io/atomic_file.hpp"
#include "app/io/hdf5_file.hpp"
#include "app/io/hdf5_util.hpp"

namespace runout::run {

namespace {

constexpr const char* kFormat = "runout checkpoint";

template <class T>
const H5::PredType& h5_type();
template <> const H5::PredType& h5_type<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <> const H5::PredType& h5_type<std::uint64_t>() { return H5::PredType::NATIVE_UINT64; }
template <> const H5::PredType& h5_type<std::uint32_t>() { return H5::PredType::NATIVE_UINT32; }
template <> const H5::PredType& h5_type<std::int32_t>() { return H5::PredType::NATIVE_INT32; }
template <> const H5::PredType& h5_type<std::uint16_t>() { return H5::PredType::NATIVE_UINT16; }
template <> const H5::PredType& h5_type<std::uint8_t>() { return H5::PredType::NATIVE_UINT8; }

// Every item is a 1-D dataset named as the item ('/' is not used in item names), of the
// item's own native type: the round trip is exact.
class H5State final : public core::StateVisitor {
 public:
  H5State(H5::Group& g, std::filesystem::path path, bool load)
      : g_(g), path_(std::move(path)), load_(load) {}
  [[nodiscard]] bool loading() const override { return load_; }
  void item(const char* n, std::vector<double>& v) override { io(n, v); }
  void item(const char* n, std::vector<std::uint64_t>& v) override { io(n, v); }
  void item(const char* n, std::vector<std::uint32_t>& v) override { io(n, v); }
  void item(const char* n, std::vector<std::int32_t>& v) override { io(n, v); }
  void item(const char* n, std::vector<std::uint16_t>& v) override { io(n, v); }
  void item(const char* n, std::vector<std::uint8_t>& v) override { io(n, v); }

 private:
  template <class T>
  void io(const char* name, std::vector<T>& v) {
    if (!load_) {
      const hsize_t dims[1] = {v.size()};
      H5::DataSet ds = g_.createDataSet(name, h5_type<T>(), H5::DataSpace(1, dims), io::h5::untimed_dataset());
      if (!v.empty()) ds.write(v.data(), h5_type<T>());
      return;
    }
    if (!g_.nameExists(name))
      throw io::IoError(path_.string() + ": checkpoint item '" + name +
                        "' is missing (written by another version of runout?)");
    H5::DataSet ds = g_.openDataSet(name);
    if (ds.getDataType().getSize() != sizeof(T))
      throw io::IoError(path_.string() + ": checkpoint item '" + name + "' has another type");
    v.resize(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
    if (!v.empty()) ds.read(v.data(), h5_type<T>());
  }
  H5::Group& g_;
  std::filesystem::path path_;
  bool load_;
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& h,
                      const std::function<void(core::StateVisitor&)>& visit) {
  H5::Exception::dontPrint();
  // Built in memory and written by runout, not by HDF5: a full disk is then a reported error
  // (app/io/hdf5_file.hpp).
  io::write_h5_file(path, "writing the checkpoint", [&](H5::H5File& f) {
    {
      io::h5::put_string(f, "format", kFormat);
      io::h5::put_string(f, "digest", h.digest);
      const std::vector<double> counters{static_cast<double>(h.step),
                                         static_cast<double>(h.next_snapshot),
                                         static_cast<double>(h.quiet), h.settle_wall_s};
      io::h5::put_doubles(f, "counters", counters);
      H5::Group nums = f.createGroup("numbers");
      for (const auto& [k, v] : h.numbers) io::h5::put_doubles(nums, k.c_str(), {v});
      H5::Group g = f.createGroup("state");
      H5State st(g, path, false);
      visit(st);
    }
  });
}

CheckpointHeader read_checkpoint_header(const std::filesystem::path& path) {
  H5::Exception::dontPrint();
  return io::h5::guard(path, "reading the checkpoint header", [&] {
    const std::lock_guard<std::recursive_mutex> lock(io::h5::file_mutex());
    H5::H5File f(path.string(), H5F_ACC_RDONLY);
    if (io::h5::get_string(f, "format") != kFormat)
      throw io::IoError(path.string() + ": not a runout checkpoint");
    CheckpointHeader h;
    h.digest = io::h5::get_string(f, "digest");
    const std::vector<double> c = io::h5::get_doubles(f, "counters");
    if (c.size() != 4) throw io::IoError(path.string() + ": checkpoint counters: need 4 values");
    h.step = static_cast<std::uint64_t>(c[0]);
    h.next_snapshot = static_cast<std::uint64_t>(c[1]);
    h.quiet = static_cast<std::uint64_t>(c[2]);
    h.settle_wall_s = c[3];
    H5::Group nums = f.openGroup("numbers");
    const int count = nums.getNumAttrs();
    for (int k = 0; k < count; ++k) {
      H5::Attribute a = nums.openAttribute(static_cast<unsigned>(k));
      const std::vector<double> v = io::h5::get_doubles(nums, a.getName().c_str());
      if (v.size() == 1) h.numbers[a.getName()] = v[0];
    }
    return h;
  });
}

void read_checkpoint(const std::filesystem::path& path,
                     const std::function<void(core::StateVisitor&)>& visit) {
  H5::Exception::dontPrint();
  io::h5::guard(path, "reading the checkpoint", [&] {
    const std::lock_guard<std::recursive_mutex> lock(io::h5::file_mutex());
    H5::H5File f(path.string(), H5F_ACC_RDONLY);
    H5::Group g = f.openGroup("state");
    H5State st(g, path, true);
    visit(st);
  });
}

}  // namespace runout::run
