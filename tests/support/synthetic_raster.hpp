#pragma once
// A small georeferenced test raster: one Float64 band whose pixel (i, j) holds z(x, y) at
// the pixel centre, north-up, origin (x0, y0) at the top-left corner.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <functional>
#include <string>
#include <vector>

namespace runout::test {

/// Writes the GeoTIFF; returns false if GDAL could not. epsg = 0 writes no CRS.
inline bool write_synthetic_geotiff(const std::string& path, int epsg, double x0, double y0,
                                    double pixel, int nx, int ny,
                                    const std::function<double(double, double)>& z) {
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (drv == nullptr) return false;
  GDALDatasetUniquePtr ds(drv->Create(path.c_str(), nx, ny, 1, GDT_Float64, nullptr));
  if (!ds) return false;
  double gt[6] = {x0, pixel, 0.0, y0, 0.0, -pixel};
  ds->SetGeoTransform(gt);
  if (epsg != 0) {
    OGRSpatialReference srs;
    srs.importFromEPSG(epsg);
    ds->SetSpatialRef(&srs);
  }
  std::vector<double> v(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      v[static_cast<std::size_t>(j) * nx + i] = z(x0 + (i + 0.5) * pixel, y0 - (j + 0.5) * pixel);
  return ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, nx, ny, v.data(), nx, ny, GDT_Float64,
                                        0, 0) == CE_None;
}

}  // namespace runout::test
