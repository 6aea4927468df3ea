#include "profiles/profile_csv.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace runout::profiles {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Column roles.
enum class Role { X, Z, Bedrock, Thickness, Phreatic, Zone, Marker, Status, Text, Extra };

constexpr std::array<std::string_view, 3> kXNames{"x_from_crown_m", "station_m", "x_m"};
constexpr std::array<std::string_view, 2> kZNames{"elevation_m", "z_m"};
constexpr std::array<std::string_view, 4> kTextNames{"name", "note", "comment", "source"};
// Unit suffixes accepted on extra numeric columns.
constexpr std::array<std::string_view, 6> kUnits{"_m", "_deg", "_pct", "_kpa", "_pa", "_s"};
// Quantities that need a unit: their bare names are an error with a hint.
constexpr std::array<std::string_view, 9> kBareNumeric{
    "x",       "station",        "x_from_crown", "elevation", "z",
    "bedrock", "soil_thickness", "phreatic",     "distance"};

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

template <std::size_t N>
bool one_of(std::string_view s, const std::array<std::string_view, N>& names) {
  return std::find(names.begin(), names.end(), s) != names.end();
}

// Splits one CSV record (RFC 4180 quoting, no embedded newlines).
std::vector<std::string> split_record(std::string_view line, const std::string& where) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"') {
      if (!trim(field).empty())
        throw ProfileError(where + ": a quote opens inside the unquoted field '" + field +
                           "'; quote the whole field");
      field.clear();
      quoted = was_quoted = true;
    } else if (c == ',') {
      out.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted)
    throw ProfileError(where + ": unterminated quoted field (quoted fields cannot span lines)");
  out.push_back(was_quoted ? field : trim(field));
  return out;
}

struct Column {
  std::string name;
  Role role;
};

Role classify(const std::string& name, const std::string& source, int line) {
  const std::string n = lower(name);
  if (one_of(n, kXNames)) return Role::X;
  if (one_of(n, kZNames)) return Role::Z;
  if (n == "bedrock_m") return Role::Bedrock;
  if (n == "soil_thickness_m") return Role::Thickness;
  if (n == "phreatic_m") return Role::Phreatic;
  if (n == "zone") return Role::Zone;
  if (n == "marker" || n == "description") return Role::Marker;
  if (n == "status") return Role::Status;
  if (one_of(n, kTextNames)) return Role::Text;
  for (auto u : kUnits)
    if (ends_with(n, u)) return Role::Extra;
  const std::string where = source + ":" + std::to_string(line) + ": column '" + name + "'";
  if (one_of(n, kBareNumeric))
    throw ProfileError(where + " has no unit; name it '" + n + "_m' (metres)");
  throw ProfileError(where +
                     " has no recognised unit suffix (_m, _deg, _pct, _kpa, _pa, _s) and is "
                     "not a text column (zone, marker, description, status, name, note, "
                     "comment, source)");
}

}  // namespace

double interpolate(const std::vector<double>& xs, const std::vector<double>& zs, double x) {
  if (xs.empty()) throw ProfileError("interpolate: empty polyline");
  if (x <= xs.front()) return zs.front();
  if (x >= xs.back()) return zs.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return zs[k - 1] + t * (zs[k] - zs[k - 1]);
}

Profile parse_profile_csv(std::string_view text, const std::string& source) {
  Profile p;
  p.source = source;
  std::vector<Column> cols;
  int ix = -1, iz = -1, ibed = -1, ithick = -1, iphr = -1, izone = -1, imark = -1, istat = -1;
  std::vector<double> thickness;
  std::vector<int> point_line;  // source line of each point, for later checks

  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    if (line[0] == '#') {
      p.comments.push_back(trim(std::string_view(line).substr(1)));
      continue;
    }
    const std::string where = source + ":" + std::to_string(line_no);
    auto fields = split_record(line, where);

    if (cols.empty()) {  // header
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty())
          throw ProfileError(where + ": header column " + std::to_string(c + 1) + " is empty");
        const Role r = classify(fields[c], source, line_no);
        for (const auto& prev : cols)
          if (lower(prev.name) == lower(fields[c]))
            throw ProfileError(where + ": column '" + fields[c] + "' appears twice");
        auto set = [&](int& slot, const char* what) {
          if (slot >= 0)
            throw ProfileError(where + ": columns '" + cols[slot].name + "' and '" + fields[c] +
                               "' both give the " + what + "; keep one");
          slot = static_cast<int>(c);
        };
        switch (r) {
          case Role::X:
            set(ix, "station");
            break;
          case Role::Z:
            set(iz, "ground elevation");
            break;
          case Role::Bedrock:
            set(ibed, "bedrock");
            break;
          case Role::Thickness:
            set(ithick, "bedrock");
            break;
          case Role::Phreatic:
            set(iphr, "phreatic surface");
            break;
          case Role::Zone:
            set(izone, "zone");
            break;
          case Role::Marker:
            set(imark, "marker");
            break;
          case Role::Status:
            set(istat, "status");
            break;
          case Role::Text:
          case Role::Extra:
            break;
        }
        cols.push_back({fields[c], r});
      }
      if (ibed >= 0 && ithick >= 0)
        throw ProfileError(where + ": both 'bedrock_m' and 'soil_thickness_m' given; keep one");
      if (ix < 0)
        throw ProfileError(where +
                           ": no station column; need one of x_from_crown_m, "
                           "station_m, x_m");
      if (iz < 0) throw ProfileError(where + ": no elevation column; need elevation_m or z_m");
      if (ibed >= 0) p.bedrock.emplace();
      if (iphr >= 0) p.phreatic.emplace();
      p.x_column = cols[ix].name;
      for (const auto& c : cols)
        if (c.role == Role::Extra) p.extra[c.name];
      continue;
    }

    if (fields.size() != cols.size())
      throw ProfileError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                         std::to_string(cols.size()) + " (quote fields that contain commas)");
    auto number = [&](std::size_t c) {
      const std::string& s = fields[c];
      const std::string at = where + ", column '" + cols[c].name + "': value '" + s + "'";
      if (s.empty()) throw ProfileError(at + " is empty; need a finite number");
      double v = 0.0;
      const char* end = s.data() + s.size();
      const auto res = std::from_chars(s.data(), end, v);
      if (res.ec != std::errc() || res.ptr != end)
        throw ProfileError(at + " is not a number; need a finite decimal number");
      if (!std::isfinite(v)) throw ProfileError(at + " is not finite; need a finite number");
      return v;
    };

    const double x = number(static_cast<std::size_t>(ix));
    const double z = number(static_cast<std::size_t>(iz));
    if (!p.x.empty()) {
      const double prev = p.x.back();
      const std::string at = where + ", column '" + cols[ix].name + "': value '" + fields[ix] + "'";
      if (x == prev)
        throw ProfileError(at + " duplicates the station of line " +
                           std::to_string(point_line.back()) +
                           "; stations must be strictly increasing");
      if (x < prev)
        throw ProfileError(at + " is below the previous station " + num(prev) + " m (line " +
                           std::to_string(point_line.back()) +
                           "): stations must be strictly increasing (unsorted rows, or an "
                           "overhang, which a profile cannot represent)");
    }
    p.x.push_back(x);
    p.z.push_back(z);
    point_line.push_back(line_no);
    if (ibed >= 0) {
      const double b = number(static_cast<std::size_t>(ibed));
      if (b > z)
        throw ProfileError(where + ", column '" + cols[ibed].name + "': value '" + fields[ibed] +
                           "' is above the ground (" + num(z) + " m) at station " + num(x) +
                           " m; need bedrock <= ground elevation");
      p.bedrock->push_back(b);
    }
    if (ithick >= 0) {
      const double h = number(static_cast<std::size_t>(ithick));
      if (h < 0.0)
        throw ProfileError(where + ", column '" + cols[ithick].name + "': value '" +
                           fields[ithick] + "' is negative at station " + num(x) +
                           " m (bedrock above ground); need a thickness >= 0");
      thickness.push_back(h);
    }
    if (iphr >= 0) p.phreatic->push_back(number(static_cast<std::size_t>(iphr)));
    if (izone >= 0) p.zones.push_back(fields[izone]);
    if (istat >= 0) p.status.push_back(fields[istat]);
    if (imark >= 0 && !fields[imark].empty()) p.markers.push_back({fields[imark], x});
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (cols[c].role == Role::Extra) p.extra[cols[c].name].push_back(number(c));
  }

  if (cols.empty()) throw ProfileError(source + ": no header line (only comments or empty)");
  if (p.x.size() < 2)
    throw ProfileError(source + ": " + std::to_string(p.x.size()) +
                       " data point(s); a profile needs at least 2");
  if (ithick >= 0) {
    std::vector<double> bed(p.x.size());
    for (std::size_t i = 0; i < bed.size(); ++i) bed[i] = p.z[i] - thickness[i];
    p.bedrock = std::move(bed);
  }
  return p;
}

Profile read_profile_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProfileError(path + ": cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_profile_csv(ss.str(), path);
}

}  // namespace runout::profiles
