#include "maps/raster_io.hpp"

#include <gdal_priv.h>
#include <openssl/evp.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "app/io/atomic_file.hpp"
#include "app/io/gdal_errors.hpp"
#include "maps/error.hpp"
#include "maps/rasterise.hpp"

namespace runout::maps {

namespace {

// An in-memory dataset on the grid, copied to a COG at the end (the COG driver only copies).
GDALDatasetUniquePtr mem_dataset(const Grid& grid, GDALDataType type) {
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDatasetUniquePtr ds(mem->Create("", grid.nx, grid.ny, 1, type, nullptr));
  if (!ds) throw MapError("cannot create an in-memory raster of " + std::to_string(grid.nx) +
                          " x " + std::to_string(grid.ny) + " cells");
  double gt[6] = {grid.x0_m, grid.dx_m, 0.0, grid.y0_m, 0.0, -grid.dy_m};
  ds->SetGeoTransform(gt);
  if (!grid.crs_wkt.empty()) {
    OGRSpatialReference srs;
    if (srs.importFromWkt(grid.crs_wkt.c_str()) != OGRERR_NONE)
      throw MapError("the grid's CRS cannot be read back from its WKT");
    ds->SetSpatialRef(&srs);
  }
  return ds;
}

void set_metadata(GDALDataset& ds, const Metadata& md) {
  for (const auto& [k, v] : md) ds.SetMetadataItem(k.c_str(), v.c_str());
}

void write_cog(const std::filesystem::path& path, GDALDataset& src, const char* resampling) {
  GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
  if (!cog) throw MapError(path.string() + ": this GDAL has no COG driver (GDAL >= 3.1 needed)");
  const io::GdalFirstError first;  // the cause of a failed write, not its follow-ons
  io::write_via_temporary(path, [&](const std::string& tmp) {
    // DEFLATE with the predictor (YES: horizontal differencing for integers, floating-point
    // for Float32); overviews by the given resampling; statistics left to the reader.
    const char* opts[] = {"COMPRESS=DEFLATE", "PREDICTOR=YES", "BLOCKSIZE=512", nullptr,
                          nullptr};
    const std::string res = std::string("RESAMPLING=") + resampling;
    opts[3] = res.c_str();
    CPLErrorReset();
    GDALDatasetUniquePtr out(cog->CreateCopy(tmp.c_str(), &src, FALSE,
                                             const_cast<char**>(opts), nullptr, nullptr));
    if (!out) {
      const std::string last = CPLGetLastErrorMsg();
      throw MapError(path.string() + ": GDAL COG driver could not write it: " + last +
                     first.note(last));
    }
    out.reset();  // closes and flushes
    // The COG driver can report a failed write (a full disk) and still return a dataset, and
    // closing reports only through the error state: without this check a truncated raster
    // was renamed as complete (tests/cli/full_disk.sh).
    if (first.failed())
      throw MapError(path.string() + ": GDAL COG driver could not write it: " + first.first());
    // Category names and the like that GeoTIFF cannot hold go to a PAM side file
    // (NAME.aux.xml); it is moved beside the final name before the raster itself appears.
    const std::filesystem::path aux_tmp = tmp + ".aux.xml";
    std::error_code ec;
    if (std::filesystem::exists(aux_tmp, ec)) {
      std::filesystem::rename(aux_tmp, path.string() + ".aux.xml", ec);
      if (ec)
        throw MapError(path.string() + ".aux.xml: cannot rename the side file: " + ec.message());
    } else {
      std::filesystem::remove(path.string() + ".aux.xml", ec);  // a stale one from before
    }
  });
}

}  // namespace

void write_float_raster(const std::filesystem::path& path, const Grid& grid,
                        const std::vector<double>& values, const std::string& description,
                        const std::string& unit, const Metadata& metadata) {
  if (values.size() != grid.cells())
    throw MapError(path.string() + ": " + std::to_string(values.size()) + " values for " +
                   std::to_string(grid.cells()) + " cells");
  GDALDatasetUniquePtr ds = mem_dataset(grid, GDT_Float32);
  GDALRasterBand* b = ds->GetRasterBand(1);
  std::vector<float> v(values.begin(), values.end());
  if (b->RasterIO(GF_Write, 0, 0, grid.nx, grid.ny, v.data(), grid.nx, grid.ny, GDT_Float32, 0,
                  0) != CE_None)
    throw MapError(path.string() + ": filling the in-memory raster failed");
  b->SetNoDataValue(kNodata);
  b->SetDescription(description.c_str());
  b->SetUnitType(unit.c_str());
  set_metadata(*ds, metadata);
  write_cog(path, *ds, "NEAREST");
}

void write_class_raster(const std::filesystem::path& path, const Grid& grid,
                        const std::vector<std::uint8_t>& codes, const IntensityRules& rules,
                        const std::string& description, const Metadata& metadata) {
  if (codes.size() != grid.cells())
    throw MapError(path.string() + ": " + std::to_string(codes.size()) + " codes for " +
                   std::to_string(grid.cells()) + " cells");
  GDALDatasetUniquePtr ds = mem_dataset(grid, GDT_Byte);
  GDALRasterBand* b = ds->GetRasterBand(1);
  std::vector<std::uint8_t> v = codes;
  if (b->RasterIO(GF_Write, 0, 0, grid.nx, grid.ny, v.data(), grid.nx, grid.ny, GDT_Byte, 0,
                  0) != CE_None)
    throw MapError(path.string() + ": filling the in-memory raster failed");
  b->SetNoDataValue(kClassNodata);
  b->SetDescription(description.c_str());
  // Colour table: 0 = none (transparent white), the rule's classes, 255 = not assessed
  // (transparent); other entries transparent black.
  GDALColorTable ct;
  std::vector<std::string> names(256);
  for (int c = 0; c < 256; ++c) {
    const GDALColorEntry e{0, 0, 0, 0};
    ct.SetColorEntry(c, &e);
  }
  const GDALColorEntry none{255, 255, 255, 0};
  ct.SetColorEntry(0, &none);
  names[0] = "none (reached by no flow)";
  names[kClassNodata] = "not assessed";
  for (const auto& cl : rules.classes) {
    const GDALColorEntry e{cl.rgb[0], cl.rgb[1], cl.rgb[2], 255};
    ct.SetColorEntry(cl.code, &e);
    names[cl.code] = cl.name;
  }
  b->SetColorTable(&ct);
  b->SetColorInterpretation(GCI_PaletteIndex);
  // Category names by code from 0 to 255 (GDAL's list is indexed by the pixel value).
  CPLStringList cats;
  for (int c = 0; c <= kClassNodata; ++c) cats.AddString(names[c].c_str());
  b->SetCategoryNames(cats.List());
  Metadata md = metadata;
  md.emplace_back("CLASS_0", "none (reached by no flow)");
  for (const auto& cl : rules.classes)
    md.emplace_back("CLASS_" + std::to_string(cl.code), cl.name);
  md.emplace_back("CLASS_255", "not assessed (nodata)");
  set_metadata(*ds, md);
  write_cog(path, *ds, "MODE");
}

std::string sha256_of_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(path.string() + ": cannot open to compute its SHA-256");
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
    throw MapError("SHA-256: OpenSSL could not start a digest");
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw MapError(path.string() + ": read error while computing its SHA-256");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx.get(), md, &len);
  std::string hex;
  char h[3];
  for (unsigned int i = 0; i < len; ++i) {
    std::snprintf(h, sizeof h, "%02x", md[i]);
    hex += h;
  }
  return hex;
}

}  // namespace runout::maps
