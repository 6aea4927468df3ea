#include "maps/vectors.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "app/io/atomic_file.hpp"
#include "maps/error.hpp"

namespace runout::maps {

namespace {

void check(OGRErr e, const std::filesystem::path& p, const std::string& what) {
  if (e != OGRERR_NONE)
    throw MapError(p.string() + ": " + what + " failed: " + CPLGetLastErrorMsg());
}

void polygon_layer(GDALDataset& ds, const std::filesystem::path& path, const char* name,
                   const char* description, const HazardRasters& r, int which, double threshold,
                   OGRSpatialReference* srs) {
  OGRLayer* layer = ds.CreateLayer(name, srs, wkbPolygon, nullptr);
  if (!layer) throw MapError(path.string() + ": cannot create layer '" + name + "'");
  layer->SetMetadataItem("DESCRIPTION", description);
  OGRFieldDefn fv("value", OFTInteger);
  OGRFieldDefn fa("area_m2", OFTReal);
  OGRFieldDefn ft("threshold_m", OFTReal);
  for (auto* f : {&fv, &fa, &ft}) check(layer->CreateField(f), path, "creating a field");

  // The cell mask as an in-memory Byte band; GDALPolygonize traces its connected areas
  // of 1 (the mask band leaves the 0 cells out).
  const Grid& g = r.grid;
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDatasetUniquePtr m(mem->Create("", g.nx, g.ny, 1, GDT_Byte, nullptr));
  double gt[6] = {g.x0_m, g.dx_m, 0.0, g.y0_m, 0.0, -g.dy_m};
  m->SetGeoTransform(gt);
  std::vector<std::uint8_t> mask = extent_mask(r, which, threshold);
  GDALRasterBand* b = m->GetRasterBand(1);
  if (b->RasterIO(GF_Write, 0, 0, g.nx, g.ny, mask.data(), g.nx, g.ny, GDT_Byte, 0, 0) != CE_None)
    throw MapError(path.string() + ": filling the mask failed");
  if (GDALPolygonize(b, b, layer, 0, nullptr, nullptr, nullptr) != CE_None)
    throw MapError(path.string() + ": polygonising layer '" + name + "' failed: " +
                   CPLGetLastErrorMsg());
  // Area and threshold on every polygon.
  layer->ResetReading();
  std::vector<std::unique_ptr<OGRFeature>> feats;
  for (auto& f : *layer) feats.emplace_back(f.release());
  for (auto& f : feats) {
    const OGRGeometry* geom = f->GetGeometryRef();
    f->SetField("area_m2", geom ? geom->toPolygon()->get_Area() : 0.0);
    f->SetField("threshold_m", threshold);
    check(layer->SetFeature(f.get()), path, "updating a polygon");
  }
}

}  // namespace

std::string field_name_part(const std::string& name) {
  std::string s;
  for (unsigned char c : name) s += std::isalnum(c) ? static_cast<char>(std::tolower(c)) : '_';
  return s.empty() ? "marker" : s;
}

std::vector<std::uint8_t> extent_mask(const HazardRasters& r, int which, double threshold) {
  const auto& v = which == 0 ? r.max_flow_height_m : r.deposit_depth_m;
  std::vector<std::uint8_t> m(v.size(), 0);
  for (std::size_t c = 0; c < v.size(); ++c)
    m[c] = r.intensity[c] != kClassNodata && v[c] >= threshold && v[c] > 0.0 ? 1 : 0;
  return m;
}

void write_extent_gpkg(const std::filesystem::path& path, const HazardRasters& r,
                       const ExtentOptions& opt, const std::vector<MapTransect>& transects,
                       const std::vector<TransectSummary>& summaries,
                       const std::vector<MarkerSpan>& markers) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
  if (!drv) throw MapError(path.string() + ": this GDAL has no GeoPackage driver");
  OGRSpatialReference srs;
  const bool has_srs = !r.grid.crs_wkt.empty() &&
                       srs.importFromWkt(r.grid.crs_wkt.c_str()) == OGRERR_NONE;
  io::write_via_temporary(path, [&](const std::string& tmp) {
    GDALDatasetUniquePtr ds(drv->Create(tmp.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (!ds) throw MapError(path.string() + ": cannot create the GeoPackage");
    const std::string imp = "cells with max flow height >= " + std::to_string(opt.impact_threshold_m) +
                            " m (runout map; interpolated between transects)";
    const std::string dep = "cells with deposit depth (vertical) >= " +
                            std::to_string(opt.deposit_threshold_m) + " m (runout map)";
    polygon_layer(*ds, path, "impact", imp.c_str(), r, 0, opt.impact_threshold_m,
                  has_srs ? &srs : nullptr);
    polygon_layer(*ds, path, "deposit", dep.c_str(), r, 1, opt.deposit_threshold_m,
                  has_srs ? &srs : nullptr);

    OGRLayer* tl = ds->CreateLayer("transects", has_srs ? &srs : nullptr, wkbLineString, nullptr);
    if (!tl) throw MapError(path.string() + ": cannot create layer 'transects'");
    tl->SetMetadataItem("DESCRIPTION",
                        "transects through their envelope stations; runout length and angle of "
                        "reach over the stretch with max flow height >= the impact threshold");
    OGRFieldDefn fid_("id", OFTString);
    check(tl->CreateField(&fid_), path, "creating a field");
    const char* reals[] = {"top_station_m",   "front_station_m", "runout_length_m",
                           "drop_height_m",   "tan_reach",       "reach_angle_deg",
                           "max_deposit_m",   "max_flow_height_m"};
    for (const char* n : reals) {
      OGRFieldDefn f(n, OFTReal);
      check(tl->CreateField(&f), path, "creating a field");
    }
    std::vector<std::string> marker_fields;
    for (const auto& m : markers) {
      std::string n = "arrival_s_" + field_name_part(m.name);
      while (std::find(marker_fields.begin(), marker_fields.end(), n) != marker_fields.end())
        n += "_";
      marker_fields.push_back(n);
      OGRFieldDefn f(n.c_str(), OFTReal);
      check(tl->CreateField(&f), path, "creating a field");
    }
    for (std::size_t t = 0; t < transects.size(); ++t) {
      const TransectSummary& s = summaries[t];
      OGRFeature f(tl->GetLayerDefn());
      f.SetField("id", transects[t].id.c_str());
      const double vals[] = {s.top_station_m,  s.front_station_m, s.runout_length_m,
                             s.drop_height_m,  s.tan_reach,       s.reach_angle_deg,
                             s.max_deposit_m,  s.max_flow_height_m};
      for (std::size_t k = 0; k < std::size(reals); ++k) {
        if (std::isnan(vals[k]))
          f.SetFieldNull(f.GetFieldIndex(reals[k]));
        else
          f.SetField(reals[k], vals[k]);
      }
      for (std::size_t k = 0; k < markers.size(); ++k) {
        const double a = s.marker_arrival_s[k];
        if (std::isnan(a))
          f.SetFieldNull(f.GetFieldIndex(marker_fields[k].c_str()));
        else
          f.SetField(marker_fields[k].c_str(), a);
      }
      OGRLineString ls;
      for (std::size_t i = 0; i < transects[t].x_m.size(); ++i)
        ls.addPoint(transects[t].x_m[i], transects[t].y_m[i]);
      f.SetGeometry(&ls);
      check(tl->CreateFeature(&f), path, "writing transect '" + transects[t].id + "'");
    }
    // The GeoPackage's last transaction is committed when it closes, and GDAL reports a
    // failure there (a full disk) only in its error state: unchecked, a GeoPackage missing its
    // last writes would be renamed as complete.
    CPLErrorReset();
    ds.reset();
    if (CPLGetLastErrorType() >= CE_Failure)
      throw MapError(path.string() + ": closing the GeoPackage failed: " + CPLGetLastErrorMsg());
  });
}

}  // namespace runout::maps
