#include "maps/grid.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <limits>

#include "maps/error.hpp"
#include "profiles/crs_name.hpp"

namespace runout::maps {

namespace {

GDALDatasetUniquePtr open_raster(const std::filesystem::path& p) {
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(p.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw MapError(p.string() + ": cannot open as a GDAL raster");
  return ds;
}

}  // namespace

Grid grid_of_raster(const std::filesystem::path& raster, double cell_size_m) {
  GDALDatasetUniquePtr ds = open_raster(raster);
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None)
    throw MapError(raster.string() + ": the raster has no geotransform");
  if (gt[2] != 0.0 || gt[4] != 0.0 || !(gt[1] > 0.0) || !(gt[5] < 0.0))
    throw MapError(raster.string() + ": the raster is rotated or not north-up (geotransform " +
                   std::to_string(gt[1]) + ", " + std::to_string(gt[2]) + ", " +
                   std::to_string(gt[4]) + ", " + std::to_string(gt[5]) +
                   "); warp it north-up first (gdalwarp)");
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (!srs || srs->IsEmpty())
    throw MapError(raster.string() + ": the raster has no CRS; assign one (gdal_edit.py -a_srs)");
  if (!srs->IsProjected() || std::abs(srs->GetLinearUnits() - 1.0) > 1e-12)
    throw MapError(raster.string() + ": map outputs need a projected CRS in metres; the DEM's "
                   "is not (reproject it, e.g. gdalwarp -t_srs EPSG:326zz)");
  Grid g;
  g.x0_m = gt[0];
  g.y0_m = gt[3];
  g.dx_m = gt[1];
  g.dy_m = -gt[5];
  g.nx = ds->GetRasterXSize();
  g.ny = ds->GetRasterYSize();
  char* wkt = nullptr;
  srs->exportToWkt(&wkt);
  g.crs_wkt = wkt ? wkt : "";
  CPLFree(wkt);
  g.crs_name = profiles::crs_name(*srs);
  if (cell_size_m > 0.0) {
    const double w = g.nx * g.dx_m, h = g.ny * g.dy_m;
    g.nx = std::max(1, static_cast<int>(std::lround(w / cell_size_m)));
    g.ny = std::max(1, static_cast<int>(std::lround(h / cell_size_m)));
    g.dx_m = g.dy_m = cell_size_m;
  }
  return g;
}

std::vector<double> sample_raster(const std::filesystem::path& raster, const Grid& grid) {
  GDALDatasetUniquePtr ds = open_raster(raster);
  double gt[6], inv[6];
  if (ds->GetGeoTransform(gt) != CE_None || !GDALInvGeoTransform(gt, inv))
    throw MapError(raster.string() + ": the raster has no invertible geotransform");
  GDALRasterBand* b = ds->GetRasterBand(1);
  const int nx = ds->GetRasterXSize(), ny = ds->GetRasterYSize();
  std::vector<double> z(static_cast<std::size_t>(nx) * ny);
  if (b->RasterIO(GF_Read, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float64, 0, 0) != CE_None)
    throw MapError(raster.string() + ": reading pixels failed");
  int has = 0;
  const double nodata = b->GetNoDataValue(&has);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(grid.cells(), nan);
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const double x = grid.x(i), y = grid.y(j);
      const double u = inv[0] + inv[1] * x + inv[2] * y, v = inv[3] + inv[4] * x + inv[5] * y;
      const auto pu = static_cast<long>(std::floor(u)), pv = static_cast<long>(std::floor(v));
      if (pu < 0 || pv < 0 || pu >= nx || pv >= ny) continue;
      const double val = z[static_cast<std::size_t>(pv) * nx + pu];
      if (!std::isnan(val) && !(has && val == nodata)) out[grid.index(i, j)] = val;
    }
  return out;
}

}  // namespace runout::maps
