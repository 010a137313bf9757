#include "models/world/scene_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/sensors/lrf_spec.h"
#include "models/world/embedded_files.h"

namespace omnilrf::world {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

int LineAtOffset(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 +
         static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n'));
}

// Line numbers of every key and array element, by JSON pointer ("/elements/3/radius_meters"),
// from a scan of text that nlohmann already accepted as valid JSON. Also finds duplicated keys,
// which nlohmann silently resolves to the last value.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text) : text_(text) {
    SkipSpace();
    Value("");
  }

  // The line of `pointer`, or of its nearest recorded ancestor; 0 if none.
  int LineOf(std::string pointer) const {
    while (true) {
      auto it = lines_.find(pointer);
      if (it != lines_.end()) return it->second;
      if (pointer.empty()) return 0;
      pointer.erase(pointer.rfind('/'));
    }
  }
  // The first duplicated key, as a pointer (empty if none), and its line.
  const std::string& duplicate() const { return duplicate_; }
  int duplicate_line() const { return duplicate_line_; }

 private:
  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string String() {
    std::string out;
    ++pos_;  // opening quote
    while (pos_ < text_.size() && text_[pos_] != '"') {
      if (text_[pos_] == '\\') ++pos_;
      if (pos_ < text_.size()) out += text_[pos_++];
    }
    ++pos_;  // closing quote
    return out;
  }
  void Value(const std::string& pointer) {
    lines_.emplace(pointer, line_);
    if (pos_ >= text_.size()) return;
    const char c = text_[pos_];
    if (c == '{') {
      ++pos_;
      std::set<std::string> keys;
      SkipSpace();
      while (pos_ < text_.size() && text_[pos_] != '}') {
        const int key_line = line_;
        const std::string key = String();
        std::string escaped;
        for (char k : key) escaped += k == '~' ? "~0" : k == '/' ? "~1" : std::string(1, k);
        const std::string child = pointer + "/" + escaped;
        if (!keys.insert(key).second && duplicate_.empty()) {
          duplicate_ = child;
          duplicate_line_ = key_line;
        }
        lines_.emplace(child, key_line);
        SkipSpace();
        ++pos_;  // ':'
        SkipSpace();
        Value(child);
        SkipSpace();
        if (pos_ < text_.size() && text_[pos_] == ',') ++pos_;
        SkipSpace();
      }
      ++pos_;
    } else if (c == '[') {
      ++pos_;
      SkipSpace();
      for (int index = 0; pos_ < text_.size() && text_[pos_] != ']'; ++index) {
        Value(pointer + "/" + std::to_string(index));
        SkipSpace();
        if (pos_ < text_.size() && text_[pos_] == ',') ++pos_;
        SkipSpace();
      }
      ++pos_;
    } else if (c == '"') {
      String();
    } else {
      while (pos_ < text_.size() && !std::strchr(",}] \t\r\n", text_[pos_])) ++pos_;
    }
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
  std::map<std::string, int> lines_;
  std::string duplicate_;
  int duplicate_line_ = 0;
};

// "/elements/3/radius_meters" -> "elements[3].radius_meters".
std::string Readable(const std::string& pointer) {
  std::string out;
  size_t pos = 1;
  while (pos <= pointer.size() && !pointer.empty()) {
    size_t next = pointer.find('/', pos);
    if (next == std::string::npos) next = pointer.size();
    const std::string part = pointer.substr(pos, next - pos);
    const bool index = !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit);
    if (index) {
      out += "[" + part + "]";
    } else {
      out += (out.empty() ? "" : ".") + part;
    }
    pos = next + 1;
  }
  return out.empty() ? "(top level)" : out;
}

const char* TypeName(const Json& value) {
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  return "an object";
}

// Reads one JSON object strictly: every key must be read (or declared) before Finish().
class Reader {
 public:
  Reader(const std::string& source, const LineIndex& lines) : source_(source), lines_(lines) {}

  [[noreturn]] void Fail(const std::string& pointer, const std::string& problem) const {
    throw core::DataError(source_, lines_.LineOf(pointer), Readable(pointer) + ": " + problem);
  }

  class Object {
   public:
    Object(const Reader& reader, const Json& json, std::string pointer)
        : reader_(reader), json_(json), pointer_(std::move(pointer)) {
      if (!json_.is_object()) {
        reader_.Fail(pointer_, std::string("expected an object, got ") + TypeName(json_));
      }
    }
    const std::string& pointer() const { return pointer_; }
    std::string Child(const std::string& key) const { return pointer_ + "/" + key; }
    bool Has(const std::string& key) {
      known_.insert(key);
      return json_.contains(key);
    }
    const Json& Get(const std::string& key) {
      if (!Has(key)) reader_.Fail(pointer_, "missing required key '" + key + "'");
      return json_.at(key);
    }
    std::string String(const std::string& key) {
      const Json& value = Get(key);
      if (!value.is_string()) Expected(key, "a string", value);
      return value.get<std::string>();
    }
    std::string String(const std::string& key, const std::string& fallback) {
      return Has(key) ? String(key) : fallback;
    }
    double Number(const std::string& key) {
      const Json& value = Get(key);
      if (!value.is_number()) Expected(key, "a number", value);
      return value.get<double>();
    }
    double Number(const std::string& key, double fallback) {
      return Has(key) ? Number(key) : fallback;
    }
    Eigen::Vector2d Point(const Json& value, const std::string& pointer) const {
      if (!value.is_array() || value.size() != 2 || !value[0].is_number() ||
          !value[1].is_number()) {
        reader_.Fail(pointer, std::string("expected [x, y] (two numbers), got ") +
                                  (value.is_array() ? "an array of " + std::to_string(value.size())
                                                    : std::string(TypeName(value))));
      }
      return {value[0].get<double>(), value[1].get<double>()};
    }
    Eigen::Vector2d Point(const std::string& key) { return Point(Get(key), Child(key)); }
    const Json& Array(const std::string& key) {
      const Json& value = Get(key);
      if (!value.is_array()) Expected(key, "an array", value);
      return value;
    }
    // Throws for the first key that was not read, listing the known ones.
    void Finish() const {
      for (auto it = json_.begin(); it != json_.end(); ++it) {
        if (known_.count(it.key()) == 0) {
          std::string known;
          for (const std::string& k : known_) known += (known.empty() ? "" : ", ") + k;
          reader_.Fail(Child(it.key()), "unknown key; known here: " + known);
        }
      }
    }
    // Declares keys that are valid here although this reader did not use them.
    void Declare(std::initializer_list<const char*> keys) {
      for (const char* k : keys) known_.insert(k);
    }

   private:
    [[noreturn]] void Expected(const std::string& key, const char* what, const Json& value) const {
      reader_.Fail(Child(key), std::string("expected ") + what + ", got " + TypeName(value));
    }
    const Reader& reader_;
    const Json& json_;
    std::string pointer_;
    std::set<std::string> known_;
  };

 private:
  const std::string& source_;
  const LineIndex& lines_;
};

void ReadMaterial(Reader& reader, const Json& json, const std::string& pointer, Scene* scene) {
  Reader::Object object(reader, json, pointer);
  Material material;
  material.name = object.String("name");
  material.description = object.String("description", "");
  material.optics.diffuse_reflectance = object.Number("diffuse_reflectance");
  material.optics.specular_reflectance = object.Number("specular_reflectance", 0.0);
  material.optics.specular_lobe_width_radians =
      core::DegreesToRadians(object.Number("specular_lobe_width_degrees", 0.0));
  material.optics.transmittance = object.Number("transmittance", 0.0);
  object.Finish();
  if (auto issue = FindMaterialIssue(material)) {
    reader.Fail(object.Child(issue->field), issue->problem);
  }
  if (scene->FindMaterial(material.name) != nullptr) {
    reader.Fail(object.Child("name"), "material '" + material.name + "' is already defined" +
                                          (IsBuiltinMaterial(material.name) ? " (built-in)" : ""));
  }
  scene->AddMaterial(std::move(material));
}

void ReadElement(Reader& reader, const Json& json, const std::string& pointer, Scene* scene) {
  Reader::Object object(reader, json, pointer);
  Element element;
  const std::string type = object.String("type");
  const auto parsed_type = ElementTypeFromString(type);
  if (!parsed_type) {
    reader.Fail(object.Child("type"), "'" + type + "' is unknown; known: wall, box, pillar");
  }
  element.type = *parsed_type;
  element.name = object.String("name", "");
  element.material = object.String("material");
  element.bottom_meters = object.Number("bottom_meters", 0.0);
  element.height_meters = object.Number("height_meters");
  switch (element.type) {
    case ElementType::kWall: {
      const Json& points = object.Array("points_meters");
      for (size_t i = 0; i < points.size(); ++i) {
        element.points_meters.push_back(
            object.Point(points[i], object.Child("points_meters") + "/" + std::to_string(i)));
      }
      break;
    }
    case ElementType::kBox:
      element.center_meters = object.Point("center_meters");
      element.size_meters = object.Point("size_meters");
      element.theta_degrees = object.Number("theta_degrees", 0.0);
      break;
    case ElementType::kPillar:
      element.center_meters = object.Point("center_meters");
      element.radius_meters = object.Number("radius_meters");
      break;
  }
  object.Finish();
  if (auto issue = scene->FindElementIssue(element)) {
    reader.Fail(object.Child(issue->field), issue->problem);
  }
  scene->AddElement(std::move(element));
}

double RoundForOutput(double value) {
  // Degrees converted to radians and back must print as they were read (90, not 90.00000000000001).
  const double rounded = std::round(value * 1e9) / 1e9;
  return rounded == 0.0 ? 0.0 : rounded;
}

OrderedJson PointJson(const Eigen::Vector2d& p) { return OrderedJson::array({p.x(), p.y()}); }

}  // namespace

Scene ParseScene(std::string_view json_text, const std::string& source_name) {
  Json json;
  try {
    json = Json::parse(json_text.begin(), json_text.end());
  } catch (const Json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..."; keep
    // only the explanation after the position.
    std::string what = e.what();
    const size_t colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    const size_t offset = e.byte == 0 ? 0 : e.byte - 1;
    throw core::DataError(source_name, LineAtOffset(json_text, offset), "invalid JSON: " + what);
  } catch (const Json::exception& e) {
    // Not a syntax error but a value the parser refuses (out_of_range.406 "number overflow
    // parsing '1e999'"), which carries no position: the line is that of the quoted text.
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    int line = 0;
    const size_t open = what.find('\'');
    const size_t close = open == std::string::npos ? open : what.find('\'', open + 1);
    if (close != std::string::npos && close > open + 1) {
      const size_t at = json_text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string_view::npos) line = LineAtOffset(json_text, at);
    }
    throw core::DataError(source_name, line, "invalid JSON: " + what);
  }
  const LineIndex lines(json_text);
  Reader reader(source_name, lines);
  if (!lines.duplicate().empty()) {
    throw core::DataError(source_name, lines.duplicate_line(),
                          Readable(lines.duplicate()) + ": duplicated key");
  }

  Scene scene;
  Reader::Object top(reader, json, "");
  scene.set_name(top.String("name"));
  if (scene.name().empty()) reader.Fail("/name", "is empty");
  scene.set_description(top.String("description", ""));
  const std::string sensor = top.String("sensor");
  try {
    scene.set_sensor(sensor);
  } catch (const core::InvalidInput& e) {
    reader.Fail("/sensor", e.what());
  }
  {
    Reader::Object pose(reader, top.Get("sensor_pose"), "/sensor_pose");
    const double x = pose.Number("x_meters");
    const double y = pose.Number("y_meters");
    const double theta = pose.Number("theta_degrees");
    pose.Finish();
    scene.set_sensor_pose(core::Pose2(x, y, core::DegreesToRadians(theta)));
  }
  const double height = top.Number("sensor_height_meters");
  if (!(height > 0.0)) {
    std::ostringstream problem;
    problem << height << "; must be > 0";
    reader.Fail("/sensor_height_meters", problem.str());
  }
  scene.set_sensor_height_meters(height);
  if (top.Has("materials")) {
    const Json& materials = top.Array("materials");
    for (size_t i = 0; i < materials.size(); ++i) {
      ReadMaterial(reader, materials[i], "/materials/" + std::to_string(i), &scene);
    }
  }
  const Json& elements = top.Array("elements");
  for (size_t i = 0; i < elements.size(); ++i) {
    ReadElement(reader, elements[i], "/elements/" + std::to_string(i), &scene);
  }
  top.Finish();
  return scene;
}

Scene LoadSceneFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::DataError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw core::DataError(path, 0, "read failed");
  return ParseScene(text.str(), path);
}

std::vector<std::string> BuiltinSceneNames() {
  std::vector<std::string> names;
  for (const internal::EmbeddedFile& file : internal::EmbeddedSceneFiles()) {
    std::string name(file.name);
    if (name.size() > 5 && name.ends_with(".json"))
      names.push_back(name.substr(0, name.size() - 5));
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string_view BuiltinSceneText(std::string_view name) {
  for (const internal::EmbeddedFile& file : internal::EmbeddedSceneFiles()) {
    if (file.name.size() == name.size() + 5 && file.name.starts_with(name) &&
        file.name.ends_with(".json")) {
      return file.contents;
    }
  }
  std::string known;
  for (const std::string& n : BuiltinSceneNames()) known += (known.empty() ? "" : ", ") + n;
  throw core::InvalidInput("unknown scene '" + std::string(name) + "'; built-in scenes: " + known +
                           " (or give the path of a .json scene file)");
}

Scene LoadScene(const std::string& name_or_path) {
  std::error_code error;
  const bool is_path = std::filesystem::is_regular_file(name_or_path, error) ||
                       name_or_path.find('/') != std::string::npos ||
                       name_or_path.ends_with(".json");
  if (is_path) return LoadSceneFile(name_or_path);
  return ParseScene(BuiltinSceneText(name_or_path), "data/scenes/" + name_or_path + ".json");
}

std::string SceneToJson(const Scene& scene) {
  OrderedJson json;
  json["name"] = scene.name();
  json["description"] = scene.description();
  json["sensor"] = scene.sensor();
  json["sensor_pose"] = {
      {"x_meters", scene.sensor_pose().x()},
      {"y_meters", scene.sensor_pose().y()},
      {"theta_degrees", RoundForOutput(core::RadiansToDegrees(scene.sensor_pose().theta()))}};
  json["sensor_height_meters"] = scene.sensor_height_meters();
  OrderedJson materials = OrderedJson::array();
  for (const Material& m : scene.materials()) {
    if (IsBuiltinMaterial(m.name)) continue;
    OrderedJson entry;
    entry["name"] = m.name;
    if (!m.description.empty()) entry["description"] = m.description;
    entry["diffuse_reflectance"] = m.optics.diffuse_reflectance;
    entry["specular_reflectance"] = m.optics.specular_reflectance;
    entry["specular_lobe_width_degrees"] =
        RoundForOutput(core::RadiansToDegrees(m.optics.specular_lobe_width_radians));
    entry["transmittance"] = m.optics.transmittance;
    materials.push_back(std::move(entry));
  }
  if (!materials.empty()) json["materials"] = std::move(materials);
  OrderedJson elements = OrderedJson::array();
  for (const Element& e : scene.elements()) {
    OrderedJson entry;
    entry["type"] = std::string(ToString(e.type));
    if (!e.name.empty()) entry["name"] = e.name;
    entry["material"] = e.material;
    entry["bottom_meters"] = e.bottom_meters;
    entry["height_meters"] = e.height_meters;
    switch (e.type) {
      case ElementType::kWall: {
        OrderedJson points = OrderedJson::array();
        for (const Eigen::Vector2d& p : e.points_meters) points.push_back(PointJson(p));
        entry["points_meters"] = std::move(points);
        break;
      }
      case ElementType::kBox:
        entry["center_meters"] = PointJson(e.center_meters);
        entry["size_meters"] = PointJson(e.size_meters);
        entry["theta_degrees"] = e.theta_degrees;
        break;
      case ElementType::kPillar:
        entry["center_meters"] = PointJson(e.center_meters);
        entry["radius_meters"] = e.radius_meters;
        break;
    }
    elements.push_back(std::move(entry));
  }
  json["elements"] = std::move(elements);
  return json.dump(2) + "\n";
}

}  // namespace omnilrf::world
