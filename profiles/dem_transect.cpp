#include "profiles/dem_transect.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>

#include "profiles/crs_name.hpp"

namespace runout::profiles {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// At most this many stations per line (10 million: 10 000 km at 1 m; 4 vectors of doubles,
// 320 MB) so that a corrupt line fails with a message instead of exhausting memory.
constexpr double kMaxStations = 1e7;

struct CtDeleter {
  void operator()(OGRCoordinateTransformation* ct) const {
    OGRCoordinateTransformation::DestroyCT(ct);
  }
};
using CtPtr = std::unique_ptr<OGRCoordinateTransformation, CtDeleter>;

// x = easting/longitude, y = northing/latitude, whatever the CRS's axis order.
OGRSpatialReference gis_order(const OGRSpatialReference& s) {
  OGRSpatialReference c(s);
  c.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return c;
}

CtPtr transform(const OGRSpatialReference& from, const OGRSpatialReference& to,
                const std::string& what) {
  CtPtr ct(OGRCreateCoordinateTransformation(&from, &to));
  if (!ct) throw ProfileError(what + ": no coordinate transformation between the CRSs");
  return ct;
}

// The raster band with its geotransform, read as doubles over a pixel window on demand.
class Dem {
 public:
  Dem(const std::string& path, int band_no) : path_(path) {
    ds_.reset(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    if (!ds_) throw ProfileError(path + ": cannot open as a GDAL raster");
    const OGRSpatialReference* srs = ds_->GetSpatialRef();
    if (!srs || srs->IsEmpty())
      throw ProfileError(path +
                         ": the raster has no coordinate reference system; assign one "
                         "(e.g. gdal_edit.py -a_srs EPSG:32643)");
    srs_ = gis_order(*srs);
    if (band_no < 1 || band_no > ds_->GetRasterCount())
      throw ProfileError(path + ": band " + std::to_string(band_no) +
                         " does not exist; the "
                         "raster has " +
                         std::to_string(ds_->GetRasterCount()));
    band_ = ds_->GetRasterBand(band_no);
    int has = 0;
    nodata_ = band_->GetNoDataValue(&has);
    has_nodata_ = has != 0;
    if (ds_->GetGeoTransform(gt_) != CE_None)
      throw ProfileError(path + ": the raster has no geotransform");
    if (!GDALInvGeoTransform(gt_, inv_))
      throw ProfileError(path + ": the geotransform is not invertible");
    nx_ = ds_->GetRasterXSize();
    ny_ = ds_->GetRasterYSize();
    // Bilinear interpolation reads a 2 x 2 block of pixel centres (found by fuzzing: a
    // 1-pixel-wide raster made the block start at pixel -1).
    if (nx_ < 2 || ny_ < 2)
      throw ProfileError(path + ": the raster is " + std::to_string(nx_) + " x " +
                         std::to_string(ny_) + " pixels; sampling needs at least 2 x 2");
  }

  [[nodiscard]] const OGRSpatialReference& srs() const { return srs_; }

  /// Whether a map point (DEM CRS) lies within the pixel centres (false for NaN).
  [[nodiscard]] bool covers(double x, double y) const {
    const double u = inv_[0] + inv_[1] * x + inv_[2] * y - 0.5;
    const double v = inv_[3] + inv_[4] * x + inv_[5] * y - 0.5;
    return u >= 0.0 && v >= 0.0 && u <= nx_ - 1 && v <= ny_ - 1;
  }
  [[nodiscard]] const std::string& path() const { return path_; }

  // Bilinear elevations at map points (DEM CRS) between pixel centres. `who` names the
  // line; stations name the samples in errors.
  std::vector<double> sample(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& station, const std::string& who) {
    const std::size_t n = x.size();
    std::vector<double> u(n), v(n);
    int i0 = nx_, i1 = -1, j0 = ny_, j1 = -1;
    for (std::size_t k = 0; k < n; ++k) {
      // Pixel coordinates with pixel centres at integers.
      u[k] = inv_[0] + inv_[1] * x[k] + inv_[2] * y[k] - 0.5;
      v[k] = inv_[3] + inv_[4] * x[k] + inv_[5] * y[k] - 0.5;
      // Checked before the conversion to int (found by fuzzing: a point at 1e300 m made
      // static_cast<int> undefined behaviour); false for NaN as well.
      const bool inside = u[k] >= 0.0 && v[k] >= 0.0 && u[k] <= nx_ - 1 && v[k] <= ny_ - 1;
      if (!inside)
        throw ProfileError(who + ": station " + num(station[k]) + " m at (" + num(x[k]) + ", " +
                           num(y[k]) + ") lies outside the pixel centres of " + path_ +
                           "; the whole line must lie inside the raster");
      const int iu = static_cast<int>(std::floor(u[k])), jv = static_cast<int>(std::floor(v[k]));
      i0 = std::min(i0, iu);
      j0 = std::min(j0, jv);
      i1 = std::max(i1, std::min(iu + 1, nx_ - 1));
      j1 = std::max(j1, std::min(jv + 1, ny_ - 1));
    }
    const int w = i1 - i0 + 1, h = j1 - j0 + 1;
    std::vector<double> win(static_cast<std::size_t>(w) * h);
    if (band_->RasterIO(GF_Read, i0, j0, w, h, win.data(), w, h, GDT_Float64, 0, 0) != CE_None)
      throw ProfileError(path_ + ": reading pixels failed");
    std::vector<double> z(n);
    for (std::size_t k = 0; k < n; ++k) {
      const int iu = std::min(static_cast<int>(std::floor(u[k])), nx_ - 2);
      const int jv = std::min(static_cast<int>(std::floor(v[k])), ny_ - 2);
      const double fu = u[k] - iu, fv = v[k] - jv;
      auto at = [&](int i, int j) {
        const double val = win[static_cast<std::size_t>(j - j0) * w + (i - i0)];
        if (std::isnan(val) || (has_nodata_ && val == nodata_))
          throw ProfileError(who + ": nodata in " + path_ + " at pixel (" + std::to_string(i) +
                             ", " + std::to_string(j) + ") next to station " + num(station[k]) +
                             " m; fill the DEM or move the line");
        return val;
      };
      z[k] = (1 - fu) * (1 - fv) * at(iu, jv) + fu * (1 - fv) * at(iu + 1, jv) +
             (1 - fu) * fv * at(iu, jv + 1) + fu * fv * at(iu + 1, jv + 1);
    }
    return z;
  }

 private:
  std::string path_;
  GDALDatasetUniquePtr ds_;
  GDALRasterBand* band_ = nullptr;
  OGRSpatialReference srs_;
  double gt_[6] = {}, inv_[6] = {};
  double nodata_ = 0.0;
  bool has_nodata_ = false;
  int nx_ = 0, ny_ = 0;
};

}  // namespace

Profile Transect::to_profile(const std::string& raster) const {
  Profile p;
  p.source = "dem:" + raster + "#" + name;
  p.comments.push_back("sampled from " + raster + " along '" + name + "' in " + crs);
  p.x_column = "station_m";
  p.x = station_m;
  p.z = z_m;
  return p;
}

std::vector<Transect> sample_transects(const std::string& raster_path,
                                       const std::string& lines_path, const TransectOptions& opt) {
  if (!(opt.spacing_m > 0.0) || !std::isfinite(opt.spacing_m))
    throw ProfileError("transects: spacing " + num(opt.spacing_m) + " m is invalid; need > 0");
  // Once per process: GDALAllRegister re-creates every driver that is not registered, which
  // costs far more than sampling a short line (and would undo a caller's GDAL_SKIP).
  static std::once_flag gdal_registered;
  std::call_once(gdal_registered, [] { GDALAllRegister(); });
  Dem dem(raster_path, opt.band);

  GDALDatasetUniquePtr vds(
      GDALDataset::Open(lines_path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!vds) throw ProfileError(lines_path + ": cannot open as an OGR vector dataset");
  OGRLayer* layer = opt.layer.empty() ? vds->GetLayer(0) : vds->GetLayerByName(opt.layer.c_str());
  if (!layer)
    throw ProfileError(lines_path + ": no layer " +
                       (opt.layer.empty() ? "" : "'" + opt.layer + "'"));
  // A layer without CRS is taken to be in the DEM's CRS.
  const OGRSpatialReference line_srs =
      layer->GetSpatialRef() ? gis_order(*layer->GetSpatialRef()) : dem.srs();

  const bool geographic = dem.srs().IsGeographic();
  if (!geographic && std::abs(dem.srs().GetLinearUnits() - 1.0) > 1e-12)
    throw ProfileError(raster_path + ": CRS " + crs_name(dem.srs()) + " has units of " +
                       num(dem.srs().GetLinearUnits()) +
                       " m; stations need metres: reproject the DEM");
  CtPtr to_dem;
  if (!line_srs.IsSame(&dem.srs())) to_dem = transform(line_srs, dem.srs(), lines_path);

  std::vector<Transect> out;
  layer->ResetReading();
  for (auto& feat : *layer) {
    Transect t;
    const int name_field = feat->GetFieldIndex("name");
    t.name = name_field >= 0 && feat->IsFieldSetAndNotNull(name_field)
                 ? std::string(feat->GetFieldAsString(name_field))
                 : "feature " + std::to_string(feat->GetFID());
    const std::string who = lines_path + ": line '" + t.name + "'";
    const OGRGeometry* g = feat->GetGeometryRef();
    if (!g || g->IsEmpty()) throw ProfileError(who + " is empty");
    // A MULTILINESTRING of one part is that line: a layer declared multi-part holds its
    // single lines that way.
    const OGRwkbGeometryType type = wkbFlatten(g->getGeometryType());
    const OGRLineString* ls = nullptr;
    if (type == wkbLineString) {
      ls = g->toLineString();
    } else if (type == wkbMultiLineString) {
      const OGRMultiLineString* parts = g->toMultiLineString();
      if (parts->getNumGeometries() != 1)
        throw ProfileError(who + " is a MULTILINESTRING of " + std::to_string(parts->getNumGeometries()) +
                           " parts; a transect is one line: make each part a feature of its own "
                           "(QGIS: Vector > Geometry Tools > Multipart to Singleparts)");
      ls = parts->getGeometryRef(0);
    } else {
      throw ProfileError(who + " is a " + g->getGeometryName() +
                         "; need a LINESTRING (or a MULTILINESTRING of one part)");
    }
    if (ls->getNumPoints() < 2) throw ProfileError(who + " has fewer than 2 vertices");
    if (!ls->IsSimple())
      throw ProfileError(who + " crosses itself; a transect must be a simple line (split or redraw it)");

    // Vertices in the DEM's CRS.
    std::vector<double> vx(ls->getNumPoints()), vy(ls->getNumPoints());
    for (int k = 0; k < ls->getNumPoints(); ++k) {
      vx[k] = ls->getX(k);
      vy[k] = ls->getY(k);
    }
    if (to_dem && !to_dem->Transform(static_cast<int>(vx.size()), vx.data(), vy.data()))
      throw ProfileError(who + ": reprojection to the DEM's CRS failed");
    // Vertices first, before walking (found by fuzzing: a line thousands of km long was
    // walked into millions of stations, seconds of work, before the first one failed the
    // raster check in sample()). The stations between vertices are checked there.
    for (std::size_t k = 0; k < vx.size(); ++k)
      if (!dem.covers(vx[k], vy[k]))
        throw ProfileError(who + ": vertex " + std::to_string(k + 1) + " at (" + num(vx[k]) +
                           ", " + num(vy[k]) + ") lies outside the pixel centres of " +
                           dem.path() + "; the whole line must lie inside the raster");

    // Working CRS: the DEM's if projected, else the UTM zone of the line's centroid.
    CtPtr to_work, to_dem_back;
    OGRSpatialReference work = dem.srs();
    if (geographic) {
      double lon = 0.0, lat = 0.0;
      for (std::size_t k = 0; k < vx.size(); ++k) {
        lon += vx[k] / static_cast<double>(vx.size());
        lat += vy[k] / static_cast<double>(vx.size());
      }
      // UTM zones are 6 deg wide from 180 W; EPSG 326zz north, 327zz south.
      // Clamped before the conversion to int (an absurd longitude is then caught by the
      // projection or the raster bounds, not undefined behaviour); NaN gives zone 1.
      const double zone_f = std::floor((lon + 180.0) / 6.0) + 1.0;
      const int zone = zone_f >= 1.0 ? static_cast<int>(std::min(zone_f, 60.0)) : 1;
      OGRSpatialReference utm;
      utm.importFromEPSG((lat >= 0.0 ? 32600 : 32700) + zone);
      work = gis_order(utm);
      to_work = transform(dem.srs(), work, who);
      to_dem_back = transform(work, dem.srs(), who);
      if (!to_work->Transform(static_cast<int>(vx.size()), vx.data(), vy.data()))
        throw ProfileError(who + ": projection to UTM failed");
      t.utm_from_geographic = true;
    }
    t.crs = crs_name(work);

    // The number of stations is bounded before walking (found by fuzzing: a line to 1e11 m
    // at 1 m spacing tried to allocate 1e11 samples before the raster check could fail).
    double length_m = 0.0;
    for (std::size_t k = 0; k + 1 < vx.size(); ++k)
      length_m += std::hypot(vx[k + 1] - vx[k], vy[k + 1] - vy[k]);
    if (!std::isfinite(length_m))
      throw ProfileError(who + ": vertex coordinates are not finite in " + crs_name(work));
    if (length_m / opt.spacing_m > kMaxStations)
      throw ProfileError(who + " is " + num(length_m) + " m long: at spacing " +
                         num(opt.spacing_m) + " m that is more than " + num(kMaxStations) +
                         " stations; use a larger spacing or a shorter line");

    // Walk the polyline at the spacing; the last vertex closes it.
    double base = 0.0;
    for (std::size_t k = 0; k + 1 < vx.size(); ++k) {
      const double len = std::hypot(vx[k + 1] - vx[k], vy[k + 1] - vy[k]);
      if (len == 0.0) continue;
      double s = t.station_m.empty() ? 0.0 : t.station_m.back() + opt.spacing_m;
      for (; s < base + len; s += opt.spacing_m) {
        const double f = (s - base) / len;
        t.station_m.push_back(s);
        t.map_x.push_back(vx[k] + f * (vx[k + 1] - vx[k]));
        t.map_y.push_back(vy[k] + f * (vy[k + 1] - vy[k]));
      }
      base += len;
    }
    if (base == 0.0) throw ProfileError(who + " has zero length");
    if (base - t.station_m.back() > 1e-9 * std::max(1.0, base)) {
      t.station_m.push_back(base);
      t.map_x.push_back(vx.back());
      t.map_y.push_back(vy.back());
    }

    std::vector<double> sx = t.map_x, sy = t.map_y;
    if (to_dem_back && !to_dem_back->Transform(static_cast<int>(sx.size()), sx.data(), sy.data()))
      throw ProfileError(who + ": projection back to the DEM's CRS failed");
    t.z_m = dem.sample(sx, sy, t.station_m, who);
    out.push_back(std::move(t));
  }
  if (out.empty()) throw ProfileError(lines_path + ": the layer has no features");
  return out;
}

}  // namespace runout::profiles
