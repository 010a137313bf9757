#include "calibration/rig.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <type_traits>
#include <utility>

#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

using nlohmann::json;

// ---- Where each key and array element of a rig file's text is (nlohmann::json keeps no
// positions). Keys are JSON pointers ("/centre/centre/0"); the text is known to be valid JSON.

std::string EscapePointerToken(const std::string& token) {
  std::string out;
  for (char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::map<std::string, int> IndexLines(std::string_view text) {
  struct Frame {
    bool object = false;
    std::string pointer;
    int index = 0;              // arrays: the element being read
    bool expecting_key = true;  // objects
    std::string key;            // objects: the last key
  };
  std::map<std::string, int> lines;
  std::vector<Frame> stack;
  int line = 1;
  // The pointer of the value that starts here, recording its line.
  const auto value_pointer = [&]() -> std::string {
    if (stack.empty()) return "";
    const Frame& f = stack.back();
    std::string p =
        f.pointer + "/" + (f.object ? EscapePointerToken(f.key) : std::to_string(f.index));
    lines.emplace(p, line);
    return p;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '"') {
      std::string s;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < text.size()) {
          const char e = text[++i];
          s += e == 'n' ? '\n' : e == 't' ? '\t' : e;  // enough to name a key
        } else {
          s += text[i];
        }
      }
      if (!stack.empty() && stack.back().object && stack.back().expecting_key) {
        stack.back().key = s;
        lines[stack.back().pointer + "/" + EscapePointerToken(s)] = line;
      } else {
        value_pointer();
      }
    } else if (c == '{' || c == '[') {
      stack.push_back({.object = c == '{', .pointer = value_pointer()});
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (c == ':') {
      if (!stack.empty()) stack.back().expecting_key = false;
    } else if (c == ',') {
      if (!stack.empty()) {
        ++stack.back().index;
        stack.back().expecting_key = true;
      }
    } else if (c != ' ' && c != '\t' && c != '\r') {
      value_pointer();  // a number, true, false or null (emplace keeps its first character)
    }
  }
  return lines;
}

// "/centre/centre/0" → "centre.centre[0]", the way a person names it.
std::string Dotted(const std::string& pointer) {
  std::string out;
  size_t start = 1;
  while (start <= pointer.size() && !pointer.empty()) {
    const size_t end = std::min(pointer.find('/', start), pointer.size());
    std::string token;
    for (size_t i = start; i < end; ++i) {  // unescape ~1 and ~0
      const bool escaped = pointer[i] == '~' && i + 1 < end;
      token += escaped ? (pointer[++i] == '1' ? '/' : '~') : pointer[i];
    }
    const bool index = !token.empty() && std::all_of(token.begin(), token.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c)) != 0;
    });
    out += index ? "[" + token + "]" : (out.empty() ? "" : ".") + token;
    start = end + 1;
  }
  return out;
}

std::string Shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

class Source {
 public:
  Source(std::string file, std::string_view text)
      : file_(std::move(file)), lines_(IndexLines(text)) {}

  // The line of `pointer`, or of its nearest ancestor that has one.
  int Line(std::string pointer) const {
    while (!pointer.empty()) {
      if (const auto it = lines_.find(pointer); it != lines_.end()) return it->second;
      pointer.resize(pointer.rfind('/'));
    }
    return 1;
  }
  [[noreturn]] void Fail(const std::string& pointer, const std::string& problem) const {
    throw core::DataError(file_, Line(pointer), problem);
  }

 private:
  std::string file_;
  std::map<std::string, int> lines_;
};

// ---- Values. Encode writes one; Decode checks and reads one, naming the key and what it expected.

json Encode(double v) { return v; }
json Encode(int v) { return v; }
json Encode(const std::string& v) { return v; }
// A value that may be unavailable (a σ whose covariance was singular): null.
json Encode(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(); }
json Encode(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
json Encode(const cv::Size& v) { return {v.width, v.height}; }
template <class T, size_t N>
json Encode(const std::array<T, N>& v) {
  return json(std::vector<T>(v.begin(), v.end()));
}
template <class T>
json Encode(const std::vector<T>& v) {
  json out = json::array();
  for (const T& x : v) out.push_back(Encode(x));
  return out;
}

struct At {
  const Source& source;
  const json& value;
  std::string pointer;

  [[noreturn]] void Expected(const std::string& what) const {
    source.Fail(pointer, "\"" + Dotted(pointer) + "\" = " + Shown(value) + "; expected " + what);
  }
  At Element(size_t i) const { return {source, value[i], pointer + "/" + std::to_string(i)}; }
};

void Decode(const At& at, double* v) {
  if (!at.value.is_number()) at.Expected("a number");
  *v = at.value.get<double>();
}
void Decode(const At& at, std::optional<double>* v) {
  if (at.value.is_null()) {
    v->reset();
  } else {
    Decode(at, &v->emplace());
  }
}
void Decode(const At& at, int* v) {
  if (!at.value.is_number_integer() ||
      (at.value.is_number_unsigned() &&
       at.value.get<std::uint64_t>() >
           static_cast<std::uint64_t>(std::numeric_limits<int>::max())) ||
      (!at.value.is_number_unsigned() &&
       (at.value.get<std::int64_t>() < std::numeric_limits<int>::min() ||
        at.value.get<std::int64_t>() > std::numeric_limits<int>::max()))) {
    at.Expected("an integer");
  }
  *v = at.value.get<int>();
}
void Decode(const At& at, std::string* v) {
  if (!at.value.is_string()) at.Expected("a string");
  *v = at.value.get<std::string>();
}
// Arrays of numbers of a fixed size.
void DecodeNumbers(const At& at, size_t size, const std::string& what, double* out) {
  if (!at.value.is_array() || at.value.size() != size) at.Expected(what);
  for (size_t i = 0; i < size; ++i) {
    if (!at.value[i].is_number()) at.Element(i).Expected("a number (in " + what + ")");
    out[i] = at.value[i].get<double>();
  }
}
void Decode(const At& at, Eigen::Vector2d* v) {
  DecodeNumbers(at, 2, "[x, y] (2 numbers)", v->data());
}
void Decode(const At& at, cv::Size* v) {
  Eigen::Vector2d wh = Eigen::Vector2d::Zero();
  DecodeNumbers(at, 2, "[width, height] (2 integers)", wh.data());
  if (wh.x() != std::floor(wh.x()) || wh.y() != std::floor(wh.y()) || wh.x() < 0 || wh.y() < 0 ||
      wh.x() > 1e9 || wh.y() > 1e9) {
    at.Expected("[width, height] (2 integers)");
  }
  *v = cv::Size(static_cast<int>(wh.x()), static_cast<int>(wh.y()));
}
template <size_t N>
void Decode(const At& at, std::array<double, N>* v) {
  DecodeNumbers(at, N, "an array of " + std::to_string(N) + " numbers", v->data());
}
template <class T>
void Decode(const At& at, std::vector<T>* v) {
  if (!at.value.is_array()) at.Expected("an array");
  v->clear();
  for (size_t i = 0; i < at.value.size(); ++i) {
    T x{};
    if constexpr (std::is_same_v<T, Eigen::Vector2d>) x.setZero();
    Decode(at.Element(i), &x);
    v->push_back(std::move(x));
  }
}

// ---- Visitors: one Visit per member lists its keys once, for writing and for reading.

class Writer {
 public:
  template <class T>
  void operator()(const char* key, const T& value) {
    out_[key] = Encode(value);
  }
  template <class T>
  void operator()(const char* key, const std::optional<T>& value) {
    if (value) out_[key] = Encode(*value);
  }
  void Object(const char* key, const std::function<void(Writer&)>& visit) {
    Writer inner;
    visit(inner);
    out_[key] = std::move(inner.out_);
  }
  template <class T, class Visit>
  void Objects(const char* key, std::vector<T>& values, Visit visit) {
    json array = json::array();
    for (T& value : values) {
      Writer inner;
      visit(inner, value);
      array.push_back(std::move(inner.out_));
    }
    out_[key] = std::move(array);
  }
  json Take() { return std::move(out_); }

 private:
  json out_ = json::object();
};

class Reader {
 public:
  // `at` must hold an object; `what` names it ("centre", the output of "calibrate centre").
  Reader(const At& at, const std::string& what) : at_(at) {
    if (!at.value.is_object()) at.Expected("an object (" + what + ")");
  }
  template <class T>
  void operator()(const char* key, T& value) {
    Decode(Child(key, true).value(), &value);
  }
  template <class T>
  void operator()(const char* key, std::optional<T>& value) {
    const auto child = Child(key, false);
    if (!child) {
      value.reset();
      return;
    }
    value.emplace();
    Decode(*child, &*value);
  }
  void Object(const char* key, const std::function<void(Reader&)>& visit) {
    Reader inner(Child(key, true).value(), "\"" + std::string(key) + "\"");
    visit(inner);
    inner.Finish();
  }
  template <class T, class Visit>
  void Objects(const char* key, std::vector<T>& values, Visit visit) {
    const At array = Child(key, true).value();
    if (!array.value.is_array()) array.Expected("an array of objects");
    values.assign(array.value.size(), T{});
    for (size_t i = 0; i < values.size(); ++i) {
      Reader inner(array.Element(i), "one entry of \"" + std::string(key) + "\"");
      visit(inner, values[i]);
      inner.Finish();
    }
  }
  bool Has(const char* key) const { return at_.value.contains(key); }

  // Refuses keys no visit asked for (a typo would otherwise be dropped on the next write).
  void Finish() const {
    for (const auto& [key, value] : at_.value.items()) {
      if (visited_.count(key) == 0) {
        std::string known;
        for (const std::string& k : visited_) known += (known.empty() ? "" : ", ") + k;
        at_.source.Fail(at_.pointer + "/" + EscapePointerToken(key),
                        "unknown key \"" + key + "\" in \"" + Dotted(at_.pointer) +
                            "\" (expected: " + known + ")");
      }
    }
  }

 private:
  std::optional<At> Child(const char* key, bool required) {
    visited_.insert(key);
    const auto it = at_.value.find(key);
    if (it == at_.value.end()) {
      if (!required) return std::nullopt;
      at_.source.Fail(at_.pointer,
                      "\"" + Dotted(at_.pointer) + "\" lacks the key \"" + std::string(key) + "\"");
    }
    return At{at_.source, *it, at_.pointer + "/" + EscapePointerToken(key)};
  }

  At at_;
  std::set<std::string> visited_;
};

template <class V>
void VisitCentreImage(V& v, RigCentreImage& x) {
  v("centre", x.centre_px);
  v("image", x.image);
  v("centre_stddev_px", x.centre_stddev_px);
  v("radius_px", x.radius_px);
  v("radius_stddev_px", x.radius_stddev_px);
  v("residual_rms_px", x.residual_rms_px);
  v("points", x.points);
  v("rays_with_rim", x.rays_with_rim);
  std::optional<std::vector<Eigen::Vector2d>> iterations;
  if (!x.iterations.empty()) iterations = x.iterations;
  v("iterations", iterations);
  x.iterations = iterations.value_or(std::vector<Eigen::Vector2d>{});
}

// Several images: the mean and spread, each image in "images". One image: its own entry.
bool SeveralImages(const Writer&, const RigCentre& x) { return x.images.size() != 1; }
bool SeveralImages(const Reader& r, const RigCentre&) { return r.Has("images"); }

template <class V>
void VisitCentre(V& v, RigCentre& x) {
  if (!SeveralImages(v, x)) {
    if (x.images.empty()) x.images.resize(1);
    VisitCentreImage(v, x.images.front());
    v("feature", x.feature);
    x = RigCentre::Combine(x.feature, x.images);
    return;
  }
  v("centre", x.centre_px);
  v("feature", x.feature);
  v("centre_spread_px", x.spread_px);
  v("radius_px", x.radius_px);
  v("residual_rms_px", x.residual_rms_px);
  v.Objects("images", x.images,
            [](auto& inner, RigCentreImage& image) { VisitCentreImage(inner, image); });
}

template <class V>
void VisitMirror(V& v, RigMirror& x) {
  v("a_mm", x.a_mm);
  v("b_mm", x.b_mm);
  v("c_mm", x.c_mm);
  v("conic", x.conic);
  v("centre_px", x.centre_px);
  v("residual_rms_px", x.residual_rms_px);
  v("edge_points", x.edge_points);
  v("px_per_mm", x.px_per_mm);
  v("image", x.image);
}

template <class V>
void VisitIntrinsics(V& v, RigIntrinsics& x) {
  IntrinsicsResult& r = x.result;
  Eigen::Vector2d fc(r.fx_px, r.fy_px), fc_stddev(r.fx_stddev_px, r.fy_stddev_px);
  Eigen::Vector2d cc(r.cx_px, r.cy_px), cc_stddev(r.cx_stddev_px, r.cy_stddev_px);
  double alpha_c = 0.0;  // Bouguet's skew; OpenCV's calibrateCamera keeps it 0
  v("fc", fc);
  v("fc_stddev", fc_stddev);
  v("cc", cc);
  v("cc_stddev", cc_stddev);
  v("kc", r.distortion);
  v("kc_stddev", r.distortion_stddev);
  v("alpha_c", alpha_c);
  v("rms_px", r.rms_px);
  v("per_view_rms_px", r.per_view_rms_px);
  v("image_size", r.image_size);
  v("views", r.views);
  v.Object("board", [&](auto& board) {
    board("columns", x.board.columns);
    board("rows", x.board.rows);
    board("square_mm", x.board.square_size_mm);
  });
  std::tie(r.fx_px, r.fy_px, r.fx_stddev_px, r.fy_stddev_px) =
      std::tuple(fc.x(), fc.y(), fc_stddev.x(), fc_stddev.y());
  std::tie(r.cx_px, r.cy_px, r.cx_stddev_px, r.cy_stddev_px) =
      std::tuple(cc.x(), cc.y(), cc_stddev.x(), cc_stddev.y());
}

template <class V>
void VisitUnified(V& v, UnifiedModelResult& r) {
  Eigen::Vector2d fc(r.fx_px, r.fy_px), cc(r.cx_px, r.cy_px);
  v("fc", fc);
  v("cc", cc);
  v("skew", r.skew);
  v("xi", r.xi);
  v("kc", r.distortion);
  v("rms_px", r.rms_px);
  v("image_size", r.image_size);
  v("views_given", r.given_views);
  v("views_used", r.used_views);
  std::tie(r.fx_px, r.fy_px, r.cx_px, r.cy_px) = std::tuple(fc.x(), fc.y(), cc.x(), cc.y());
}

template <class V>
void VisitCamera(V& v, CentralCalibration& x) {
  v("model", x.model);
  v("rms_px", x.rms_px);
  v("mean_error_px", x.mean_error_px);
  int views_used = static_cast<int>(x.views.size());
  v("views_used", views_used);
  v.Objects("views_rejected", x.rejected, [](V& w, RejectedView& r) {
    w("view", r.view);
    w("why", r.why);
  });
  v.Objects("views", x.views, [](V& w, CalibratedView& c) {
    w("view", c.name);
    w("corners", c.corners);
    w("rms_px", c.rms_px);
  });
  v("parameter_names", x.parameter_names);
  v("parameters", x.parameters);
  std::vector<std::optional<double>> sigma(x.parameter_sigma.begin(), x.parameter_sigma.end());
  v("parameter_sigma", sigma);
  x.parameter_sigma.clear();
  for (const auto& s : sigma) x.parameter_sigma.push_back(s.value_or(std::nan("")));
  // Derived from the parameters (written for readers; recomputed, not trusted, on reading).
  Eigen::Vector2d pp = Eigen::Vector2d::Zero();
  std::vector<std::optional<double>> pp_sigma(2);
  if (x.parameters.size() == x.parameter_names.size() && !x.parameters.empty()) {
    pp = x.PrincipalPointPx();
    pp_sigma = {x.PrincipalPointSigmaPx().x(), x.PrincipalPointSigmaPx().y()};
  }
  v("principal_point_px", pp);
  v("principal_point_sigma_px", pp_sigma);
  v("image_size", x.image_size);
  v("initial_horizon_radius_px", x.initial_horizon_radius_px);
}

template <class V>
void VisitDistancePixel(V& v, RigDistancePixel& x) {
  v("degree", x.degree);
  v("coefficients_ascending", x.coefficients);
  v("coefficient_stddev", x.coefficient_stddev);
  v("residual_rms_px", x.residual_rms_px);
  v("max_abs_residual_px", x.max_abs_residual_px);
  v("pairs", x.pairs);
}

template <class V>
void VisitRotation(V& v, RigRotation& x) {
  v("offset_degrees", x.offset_degrees);
  v("standard_error_degrees", x.standard_error_degrees);
  v("stddev_degrees", x.stddev_degrees);
  v("arithmetic_mean_degrees", x.arithmetic_mean_degrees);
  v("differences_degrees", x.differences_degrees);
  v("pairs", x.pairs);
}

template <class V>
void VisitHorizon(V& v, RigHorizon& x) {
  v("image", x.image);
  v("centre_px", x.centre_px);
  v("radius_px", x.radius_px);
  v("mean_abs_difference_px", x.mean_abs_difference_px);
  v("max_abs_difference_px", x.max_abs_difference_px);
  v("error_percent", x.error_percent);
  v("azimuths", x.azimuths);
  v("measured", x.measured);
}

template <class T, class Visit>
json Write(T value, Visit visit) {
  Writer w;
  visit(w, value);
  return w.Take();
}

template <class T, class Visit>
void Read(const Source& source, const json& rig, const char* key, const char* step,
          std::optional<T>* member, Visit visit) {
  const auto it = rig.find(key);
  if (it == rig.end()) return;
  Reader r(At{source, *it, "/" + std::string(key)},
           "the output of `omnilrf calibrate " + std::string(step) + "`");
  member->emplace();
  visit(r, **member);
  r.Finish();
}

// Calls f(key, calibrate step, member, visit) for every member of `rig`, in the order of rig.h.
template <class RigT, class F>
void ForEachMember(RigT& rig, F f) {
  f("centre", "centre", rig.centre, [](auto& v, RigCentre& x) { VisitCentre(v, x); });
  f("mirror", "mirror", rig.mirror, [](auto& v, RigMirror& x) { VisitMirror(v, x); });
  f("intrinsics", "intrinsics", rig.intrinsics,
    [](auto& v, RigIntrinsics& x) { VisitIntrinsics(v, x); });
  f("unified", "unified", rig.unified, [](auto& v, UnifiedModelResult& x) { VisitUnified(v, x); });
  f("camera", "rig", rig.camera, [](auto& v, CentralCalibration& x) { VisitCamera(v, x); });
  f("distance_pixel", "distance-pixel", rig.distance_pixel,
    [](auto& v, RigDistancePixel& x) { VisitDistancePixel(v, x); });
  f("rotation", "rotation", rig.rotation, [](auto& v, RigRotation& x) { VisitRotation(v, x); });
  f("horizon", "horizon", rig.horizon, [](auto& v, RigHorizon& x) { VisitHorizon(v, x); });
}

}  // namespace

json ToJson(const RigCentre& centre) {
  return Write(centre, [](Writer& w, RigCentre& x) { VisitCentre(w, x); });
}
json ToJson(const RigMirror& mirror) { return Write(mirror, VisitMirror<Writer>); }
json ToJson(const RigIntrinsics& intrinsics) { return Write(intrinsics, VisitIntrinsics<Writer>); }
json ToJson(const UnifiedModelResult& unified) { return Write(unified, VisitUnified<Writer>); }
json ToJson(const CentralCalibration& camera) { return Write(camera, VisitCamera<Writer>); }
json ToJson(const RigDistancePixel& distance_pixel) {
  return Write(distance_pixel, VisitDistancePixel<Writer>);
}
json ToJson(const RigRotation& rotation) { return Write(rotation, VisitRotation<Writer>); }
json ToJson(const RigHorizon& horizon) { return Write(horizon, VisitHorizon<Writer>); }

json ToJson(const Rig& rig) {
  json out = rig.other.is_object() ? rig.other : json::object();
  ForEachMember(rig, [&](const char* key, const char*, const auto& member, auto visit) {
    if (member) out[key] = Write(*member, visit);
  });
  return out;
}

Rig ParseRig(const std::string& file_name, std::string_view text) {
  json parsed;
  try {
    parsed = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based; the line is one more than the newlines before it.
    const size_t before = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + before, '\n'));
    throw core::DataError(file_name, line, std::string("rig file is not valid JSON: ") + e.what());
  } catch (const json::exception& e) {
    // e.g. out_of_range.406 "number overflow" for 3e841 (found by tests/fuzz).
    throw core::DataError(file_name, 0, std::string("rig file is not valid JSON: ") + e.what());
  }
  if (!parsed.is_object()) throw core::DataError(file_name, 0, "rig file must hold a JSON object");
  const Source source(file_name, text);
  Rig rig;
  std::set<std::string> known;
  ForEachMember(rig, [&](const char* key, const char* step, auto& member, auto visit) {
    known.insert(key);
    Read(source, parsed, key, step, &member, visit);
  });
  for (const auto& [key, value] : parsed.items()) {
    if (known.count(key) == 0) rig.other[key] = value;
  }
  return rig;
}

}  // namespace omnilrf::calibration
