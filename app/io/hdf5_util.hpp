#pragma once
// Small helpers over the HDF5 C++ API shared by the project's HDF5 files (slope.h5,
// run.h5, checkpoint.h5): attributes and 1-D datasets with a unit and a description, and
// HDF5 exceptions turned into IoError naming the file.
#include <H5Cpp.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "app/io/error.hpp"

namespace runout::io::h5 {

// One file's HDF5 work at a time in the process. The Debian library is built thread-safe
// (a lock around each C call), but the C++ API's objects are not covered by it, and a batch
// runs transects on several threads (app/batch/transect_batch.hpp), each writing its
// checkpoints and run.h5. Each function that opens a file holds this until it is closed.
inline std::recursive_mutex& file_mutex() {
  static std::recursive_mutex m;
  return m;
}

// Creation properties of every dataset the project writes: no creation and modification
// times in the object headers, so that the same inputs give the same bytes (HDF5 records
// them by default; two runs of one scenario a second apart differed only there).
inline H5::DSetCreatPropList untimed_dataset() {
  H5::DSetCreatPropList p;
  H5Pset_obj_track_times(p.getId(), false);
  return p;
}

// Runs f; an H5::Exception (not a std::exception) becomes an IoError naming the file and
// what was being done.
template <class F>
auto guard(const std::filesystem::path& path, const std::string& what, F&& f) {
  try {
    return f();
  } catch (const H5::Exception& e) {
    throw IoError(path.string() + ": " + what + ": " + e.getDetailMsg());
  }
}

inline H5::StrType vlen_string() { return H5::StrType(H5::PredType::C_S1, H5T_VARIABLE); }

inline void put_string(H5::H5Object& obj, const char* name, const std::string& value) {
  H5::Attribute a = obj.createAttribute(name, vlen_string(), H5::DataSpace(H5S_SCALAR));
  a.write(vlen_string(), value);
}

template <class T>
void put_scalar(H5::H5Object& obj, const char* name, const H5::PredType& file_type,
                const H5::PredType& mem_type, T value) {
  H5::Attribute a = obj.createAttribute(name, file_type, H5::DataSpace(H5S_SCALAR));
  a.write(mem_type, &value);
}

inline void put_doubles(H5::H5Object& obj, const char* name, const std::vector<double>& v) {
  const hsize_t dims[1] = {v.size()};
  H5::Attribute a = obj.createAttribute(name, H5::PredType::IEEE_F64LE, H5::DataSpace(1, dims));
  if (!v.empty()) a.write(H5::PredType::NATIVE_DOUBLE, v.data());
}

template <class T>
void put_dataset(H5::Group& g, const char* name, const std::vector<T>& v,
                 const H5::PredType& file_type, const H5::PredType& mem_type, const char* unit,
                 const std::string& description) {
  const hsize_t dims[1] = {v.size()};
  H5::DataSet ds = g.createDataSet(name, file_type, H5::DataSpace(1, dims), untimed_dataset());
  if (!v.empty()) ds.write(v.data(), mem_type);
  put_string(ds, "unit", unit);
  put_string(ds, "description", description);
}

inline std::string get_string(const H5::H5Object& obj, const char* name) {
  H5::Attribute a = obj.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

template <class T>
T get_scalar(const H5::H5Object& obj, const char* name, const H5::PredType& mem_type) {
  H5::Attribute a = obj.openAttribute(name);
  if (a.getSpace().getSimpleExtentNpoints() != 1)
    throw H5::AttributeIException(name, "not a single value");
  T v{};
  a.read(mem_type, &v);
  return v;
}

inline std::vector<double> get_doubles(const H5::H5Object& obj, const char* name) {
  H5::Attribute a = obj.openAttribute(name);
  std::vector<double> v(static_cast<std::size_t>(a.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) a.read(H5::PredType::NATIVE_DOUBLE, v.data());
  return v;
}

template <class T>
std::vector<T> get_dataset(const H5::Group& f, const std::filesystem::path& path,
                           const std::string& name, const H5::PredType& mem_type) {
  if (!guard(path, "looking for " + name, [&] { return f.nameExists(name); }))
    throw IoError(path.string() + ": dataset " + name + " is missing; is this a file "
                  "written by this version of runout?");
  return guard(path, "reading dataset " + name, [&] {
    H5::DataSet ds = f.openDataSet(name);
    H5::DataSpace sp = ds.getSpace();
    if (sp.getSimpleExtentNdims() != 1)
      throw IoError(path.string() + ": dataset " + name + " has " +
                    std::to_string(sp.getSimpleExtentNdims()) + " dimensions; need 1");
    std::vector<T> v(static_cast<std::size_t>(sp.getSimpleExtentNpoints()));
    if (!v.empty()) ds.read(v.data(), mem_type);
    return v;
  });
}

}  // namespace runout::io::h5
