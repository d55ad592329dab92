#include "swc/io/tree_model_file.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/number.h"

namespace swc::io {
namespace {

using multibody::Mat3;
using multibody::Vec3;
using nlohmann::json;

/// A number written as an expression of named parameters: numbers, names, pi, + - * /,
/// parentheses (see io/tree_model_file.h). Evaluated left to right with the usual precedence;
/// a failure throws the reason (without the key's path).
class Expression {
 public:
  Expression(std::string_view text, const std::map<std::string, double>& names)
      : text_(text), names_(names) {}

  double value() {
    const double v = sum();
    blanks();
    if (pos_ != text_.size()) fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw InvalidArgument(why + " at character " + std::to_string(pos_ + 1));
  }
  void blanks() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool take(char c) {
    blanks();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  double sum() {
    double v = product();
    for (;;) {
      if (take('+'))
        v += product();
      else if (take('-'))
        v -= product();
      else
        return v;
    }
  }
  double product() {
    double v = unary();
    for (;;) {
      if (take('*'))
        v *= unary();
      else if (take('/'))
        v /= unary();
      else
        return v;
    }
  }
  double unary() {
    if (take('-')) return -unary();
    if (take('+')) return unary();
    return primary();
  }
  static bool name_char(char c, bool first) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_' ||
           (!first && std::isdigit(static_cast<unsigned char>(c)));
  }
  double primary() {
    blanks();
    if (take('(')) {
      const double v = sum();
      if (!take(')')) fail("missing ')'");
      return v;
    }
    if (pos_ >= text_.size()) fail("missing a number or name");
    const std::size_t start = pos_;
    if (name_char(text_[pos_], true)) {
      while (pos_ < text_.size() && name_char(text_[pos_], false)) ++pos_;
      const std::string n(text_.substr(start, pos_ - start));
      if (n == "pi") return std::numbers::pi;
      const auto it = names_.find(n);
      if (it == names_.end()) {
        pos_ = start;
        fail("'" + n + "' is not a parameter of the file");
      }
      return it->second;
    }
    while (pos_ < text_.size() &&
           (std::isdigit(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.' ||
            ((text_[pos_] == 'e' || text_[pos_] == 'E') && pos_ > start) ||
            ((text_[pos_] == '+' || text_[pos_] == '-') && pos_ > start &&
             (text_[pos_ - 1] == 'e' || text_[pos_ - 1] == 'E'))))
      ++pos_;
    const auto v = to_double(text_.substr(start, pos_ - start));
    if (pos_ == start || !v) {
      pos_ = start;
      fail("expected a number, a name or '('");
    }
    return *v;
  }

  std::string_view text_;
  const std::map<std::string, double>& names_;
  std::size_t pos_ = 0;
};

/// The reader's state: the source for messages and the names seen so far.
class Reader {
 public:
  explicit Reader(std::string_view source) : where_("model file '" + std::string(source) + "': ") {}

  [[noreturn]] void fail(const std::string& what) const { throw InvalidArgument(where_ + what); }

  /// Rejects keys of `obj` not in `allowed` and checks that `required` ones are there.
  void keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed,
            std::initializer_list<const char*> required = {}) const {
    if (!obj.is_object()) fail(path + " must be an object {...}, got " + obj.dump());
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    for (const auto& [k, v] : obj.items()) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) fail("unknown key '" + k + "' in " + path + " (expected one of " + list + ")");
    }
    for (const char* r : required)
      if (!obj.contains(r))
        fail("missing required key '" + std::string(r) + "' in " + path + " (keys: " + list + ")");
  }

  /// A number, or an expression of the named parameters as a string.
  double number(const json& v, const std::string& path) const {
    if (v.is_string()) {
      const std::string& e = v.get_ref<const std::string&>();
      double x = 0.0;
      try {
        x = Expression(e, parameters).value();
      } catch (const InvalidArgument& why) {
        fail(
            path + " = \"" + e + "\" is invalid: " + why.what() + " (expected a number or an " +
            "expression of " +
            (parameter_list.empty() ? "pi (the file has no parameters)" : parameter_list + ", pi") +
            " with + - * / and parentheses)");
      }
      if (!std::isfinite(x))
        fail(path + " = \"" + e + "\" is " + format_double(x) + ": expected a finite number");
      return x;
    }
    if (!v.is_number()) fail(path + " must be a number, got " + v.dump());
    return v.get<double>();
  }
  /// A plain number (no expression): g, slope, mu and the parameters' values.
  double plain_number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path + " must be a number, got " + v.dump());
    return v.get<double>();
  }
  /// Whether v is a number or an expression (a string).
  static bool scalar(const json& v) { return v.is_number() || v.is_string(); }
  std::string string(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path + " must be a string, got " + v.dump());
    return v.get<std::string>();
  }
  Vec3<double> vec3(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3)
      fail(path + " must be an array of 3 numbers [x, y, z], got " + v.dump());
    return {number(v[0], path + "[0]"), number(v[1], path + "[1]"), number(v[2], path + "[2]")};
  }
  Mat3<double> mat3(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3)
      fail(path + " must be 3 rows of 3 numbers [[., ., .], [., ., .], [., ., .]], got " +
           v.dump());
    Mat3<double> A;
    for (int i = 0; i < 3; ++i) {
      const Vec3<double> r = vec3(v[i], path + "[" + std::to_string(i) + "]");
      A(i, 0) = r.x;
      A(i, 1) = r.y;
      A(i, 2) = r.z;
    }
    return A;
  }
  const json& array(const json& v, const std::string& path) const {
    if (!v.is_array()) fail(path + " must be an array [...], got " + v.dump());
    return v;
  }

  std::map<std::string, int> bodies, joints;
  std::string body_list, joint_list;
  std::map<std::string, double> parameters;  ///< the named numbers of expressions
  std::string parameter_list;                ///< their names, for messages

  int body(const json& v, const std::string& path) const {
    const std::string n = string(v, path);
    const auto it = bodies.find(n);
    if (it == bodies.end())
      fail(path + " = '" + n + "' is not a body of the tree (expected one of " + body_list + ")");
    return it->second;
  }
  int joint(const json& v, const std::string& path) const {
    const std::string n = string(v, path);
    const auto it = joints.find(n);
    if (it == joints.end())
      fail(path + " = '" + n + "' is not a joint of the tree (expected one of " + joint_list + ")");
    return it->second;
  }
  std::vector<int> joint_list_of(const json& v, const std::string& path) const {
    std::vector<int> out;
    const json& a = array(v, path);
    for (std::size_t k = 0; k < a.size(); ++k)
      out.push_back(joint(a[k], path + "[" + std::to_string(k) + "]"));
    return out;
  }
  TreePointSpec point(const json& v, const std::string& path, bool named) const {
    if (named)
      keys(v, path, {"name", "body", "point"}, {"name", "body"});
    else
      keys(v, path, {"body", "point"}, {"body"});
    TreePointSpec p;
    if (named) p.name = string(v["name"], path + ".name");
    p.body = body(v["body"], path + ".body");
    if (v.contains("point")) p.point = vec3(v["point"], path + ".point");
    return p;
  }

 private:
  std::string where_;
};

std::string parser_message(const json::exception& e) {
  std::string s = e.what();
  if (!s.empty() && s.front() == '[') {
    const auto end = s.find("] ");
    if (end != std::string::npos) s.erase(0, end + 2);
  }
  return s;
}

void read_body(const Reader& rd, const json& b, int i, int n, TreeBodySpec& out) {
  const std::string path = "bodies[" + std::to_string(i) + "]";
  rd.keys(b, path, {"name", "parent", "joint", "mass", "com", "inertia"},
          {"name", "parent", "joint", "mass"});
  // name already read (first pass)
  const json& p = b["parent"];
  if (p.is_string()) {
    const std::string s = p.get<std::string>();
    out.parent = s == "world" ? -1 : rd.body(p, path + ".parent");
  } else if (p.is_number()) {
    const double v = p.get<double>();
    if (!(v == std::floor(v) && v >= -1 && v < n))
      rd.fail(path + ".parent = " + p.dump() +
              " is invalid: expected a body name, \"world\" or an "
              "integer index -1 (the world) .. " +
              std::to_string(n - 1));
    out.parent = static_cast<int>(v);
  } else {
    rd.fail(path + ".parent must be a body name, \"world\" or an index, got " + p.dump());
  }
  const std::string jp = path + ".joint";
  const json& j = b["joint"];
  rd.keys(j, jp, {"name", "type", "axis", "origin", "rotation", "angle"}, {"type", "axis"});
  const std::string type = rd.string(j["type"], jp + ".type");
  if (type == "revolute")
    out.joint = multibody::JointType::Revolute;
  else if (type == "prismatic")
    out.joint = multibody::JointType::Prismatic;
  else
    rd.fail(jp + ".type = \"" + type + "\" is invalid: expected \"revolute\" or \"prismatic\"");
  out.axis = rd.vec3(j["axis"], jp + ".axis");
  if (j.contains("origin")) out.origin = rd.vec3(j["origin"], jp + ".origin");
  if (j.contains("rotation") && j.contains("angle"))
    rd.fail(jp + ": both rotation and angle given: expected at most one of them");
  if (j.contains("rotation")) out.rotation = rd.mat3(j["rotation"], jp + ".rotation");
  if (j.contains("angle")) {
    const double a = rd.number(j["angle"], jp + ".angle");
    if (!std::isfinite(a))
      rd.fail(jp + ".angle = " + format_double(a) + " is invalid: expected a finite number [rad]");
    out.rotation = multibody::rotation(Vec3<double>{0.0, 0.0, 1.0}, a);
  }
  out.mass = rd.number(b["mass"], path + ".mass");
  if (b.contains("com")) out.com = rd.vec3(b["com"], path + ".com");
  if (b.contains("inertia")) {
    const json& I = b["inertia"];
    const std::string ip = path + ".inertia";
    out.inertia = multibody::zero_mat3<double>();
    if (Reader::scalar(I)) {
      out.inertia(2, 2) = rd.number(I, ip);
    } else if (I.is_array() && I.size() == 3 && Reader::scalar(I[0])) {
      const Vec3<double> d = rd.vec3(I, ip);
      out.inertia(0, 0) = d.x;
      out.inertia(1, 1) = d.y;
      out.inertia(2, 2) = d.z;
    } else if (I.is_array() && I.size() == 3) {
      out.inertia = rd.mat3(I, ip);
    } else {
      rd.fail(ip +
              " must be a number (Izz), [Ixx, Iyy, Izz] or 3 rows of 3 numbers [kg m^2], got " +
              I.dump());
    }
  }
}

}  // namespace

TreeRobotSpec parse_tree_model(std::string_view text, std::string_view source,
                               const std::vector<std::pair<std::string, double>>& values) {
  const Reader rd(source);
  // Duplicate keys (legal JSON; nlohmann keeps the last silently) at every depth.
  std::vector<std::set<std::string>> open;
  std::string duplicate;
  const json::parser_callback_t detect = [&](int /*depth*/, json::parse_event_t event,
                                             json& parsed) {
    if (event == json::parse_event_t::object_start) open.emplace_back();
    if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    if (event == json::parse_event_t::key && !open.empty() && parsed.is_string()) {
      const auto& k = parsed.get_ref<const std::string&>();
      if (!open.back().insert(k).second && duplicate.empty()) duplicate = k;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text.begin(), text.end(), detect);
  } catch (const json::exception& e) {
    rd.fail("malformed JSON: " + parser_message(e));
  }
  if (!duplicate.empty()) rd.fail("key '" + duplicate + "' appears more than once in an object");
  Reader r(source);
  r.keys(j, "the model",
         {"kind", "description", "planar", "g", "slope", "mu", "parameters", "bodies",
          "stance_foot", "swing_foot", "fall_points", "springs", "actuated", "impact"},
         {"kind", "bodies", "stance_foot", "swing_foot"});
  if (r.string(j["kind"], "kind") != "tree")
    r.fail("kind = " + j["kind"].dump() + " is invalid here: expected \"tree\"");
  TreeRobotSpec s;
  if (j.contains("description")) s.description = r.string(j["description"], "description");
  if (j.contains("planar")) {
    if (!j["planar"].is_boolean())
      r.fail("planar must be true or false, got " + j["planar"].dump());
    s.planar = j["planar"].get<bool>();
  }
  if (j.contains("g")) s.g = r.plain_number(j["g"], "g");
  if (j.contains("slope")) s.slope = r.plain_number(j["slope"], "slope");
  if (j.contains("mu")) s.mu = r.plain_number(j["mu"], "mu");
  if (j.contains("parameters")) {
    const json& p = j["parameters"];
    if (!p.is_object())
      r.fail("parameters must be an object {\"NAME\": number, ...}, got " + p.dump());
    for (const auto& [name, v] : p.items()) {
      const std::string path = "parameters." + name;
      bool ident = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
      for (char c : name)
        ident = ident && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
      if (!ident || name == "g" || name == "slope" || name == "mu" || name == "pi")
        r.fail(path +
               " is an invalid name: expected a name of letters, digits and '_' not "
               "starting with a digit, other than g, slope, mu (set at the top) and pi");
      const double x = r.plain_number(v, path);
      if (!std::isfinite(x))
        r.fail(path + " = " + format_double(x) + " is invalid: expected a finite number");
      r.parameters[name] = x;
      r.parameter_list += (r.parameter_list.empty() ? "" : ", ") + name;
    }
  }
  for (const auto& [name, v] : values) {
    const auto it = r.parameters.find(name);
    if (it == r.parameters.end())
      r.fail("parameter " + name + " is not one of the file's (expected one of " +
             (r.parameter_list.empty() ? std::string("none: the file has no parameters")
                                       : r.parameter_list) +
             ")");
    it->second = v;
  }
  for (const auto& [name, v] : r.parameters) s.parameters.emplace_back(name, v);
  s.source_text = std::string(text);
  s.source_name = std::string(source);

  // Bodies: names first (parents may be named before they are read), then the rest.
  const json& bodies = r.array(j["bodies"], "bodies");
  if (bodies.empty()) r.fail("bodies is empty: expected at least one body");
  const int n = static_cast<int>(bodies.size());
  s.bodies.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::string path = "bodies[" + std::to_string(i) + "]";
    const json& b = bodies[i];
    if (!b.is_object()) r.fail(path + " must be an object {...}, got " + b.dump());
    if (!b.contains("name")) r.fail("missing required key 'name' in " + path);
    s.bodies[i].name = r.string(b["name"], path + ".name");
    if (r.bodies.count(s.bodies[i].name))
      r.fail(path + ".name = '" + s.bodies[i].name +
             "' is invalid: another body has that name (expected unique body names)");
    r.bodies[s.bodies[i].name] = i;
    r.body_list += (i ? ", " : "") + s.bodies[i].name;
    s.bodies[i].joint_name = s.bodies[i].name;
    if (b.contains("joint") && b["joint"].is_object() && b["joint"].contains("name"))
      s.bodies[i].joint_name = r.string(b["joint"]["name"], path + ".joint.name");
    if (r.joints.count(s.bodies[i].joint_name))
      r.fail(path + ".joint.name = '" + s.bodies[i].joint_name +
             "' is invalid: another joint has that name (expected unique joint names)");
    r.joints[s.bodies[i].joint_name] = i;
    r.joint_list += (i ? ", " : "") + s.bodies[i].joint_name;
  }
  for (int i = 0; i < n; ++i) read_body(r, bodies[i], i, n, s.bodies[i]);

  s.stance_foot = r.point(j["stance_foot"], "stance_foot", false);
  s.stance_foot.name = "stance_foot";
  s.swing_foot = r.point(j["swing_foot"], "swing_foot", false);
  s.swing_foot.name = "swing_foot";
  if (j.contains("fall_points")) {
    const json& a = r.array(j["fall_points"], "fall_points");
    for (std::size_t k = 0; k < a.size(); ++k)
      s.fall_points.push_back(r.point(a[k], "fall_points[" + std::to_string(k) + "]", true));
  }
  if (j.contains("springs")) {
    const json& a = r.array(j["springs"], "springs");
    for (std::size_t k = 0; k < a.size(); ++k) {
      const std::string path = "springs[" + std::to_string(k) + "]";
      r.keys(a[k], path, {"joint", "stiffness", "natural", "damping"}, {"joint", "stiffness"});
      TreeSpringSpec sp;
      sp.joint = r.joint(a[k]["joint"], path + ".joint");
      sp.stiffness = r.number(a[k]["stiffness"], path + ".stiffness");
      if (a[k].contains("natural")) sp.natural = r.number(a[k]["natural"], path + ".natural");
      if (a[k].contains("damping")) sp.damping = r.number(a[k]["damping"], path + ".damping");
      s.springs.push_back(sp);
    }
  }
  if (j.contains("actuated")) s.actuated = r.joint_list_of(j["actuated"], "actuated");
  if (j.contains("impact")) {
    const json& im = j["impact"];
    r.keys(im, "impact", {"locked", "relabel"});
    if (im.contains("locked")) s.impact_locked = r.joint_list_of(im["locked"], "impact.locked");
    if (im.contains("relabel")) {
      const json& R = r.array(im["relabel"], "impact.relabel");
      std::vector<std::vector<double>> rows;
      for (std::size_t i = 0; i < R.size(); ++i) {
        const std::string path = "impact.relabel[" + std::to_string(i) + "]";
        const json& row = r.array(R[i], path);
        std::vector<double> v;
        for (std::size_t c = 0; c < row.size(); ++c)
          v.push_back(r.number(row[c], path + "[" + std::to_string(c) + "]"));
        rows.push_back(std::move(v));
      }
      s.relabel = std::move(rows);
    }
  }
  return s;
}

TreeRobotSpec read_tree_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument("model file '" + path + "' cannot be read (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  TreeRobotSpec s = parse_tree_model(text.str(), path);
  try {
    s.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("model file '" + path + "': " + e.what());
  }
  return s;
}

std::vector<std::string> tree_parameter_names(const TreeRobotSpec& spec) {
  std::vector<std::string> n = {"g", "slope", "mu"};
  for (const auto& p : spec.parameters) n.push_back(p.first);
  return n;
}

namespace {
[[noreturn]] void unknown_parameter(const TreeRobotSpec& spec, const std::string& name) {
  std::string list;
  for (const auto& n : tree_parameter_names(spec)) list += (list.empty() ? "" : ", ") + n;
  throw InvalidArgument("parameter " + name + " is not one of the tree's: expected one of " + list);
}
}  // namespace

double tree_parameter(const TreeRobotSpec& spec, const std::string& name) {
  if (name == "g") return spec.g;
  if (name == "slope") return spec.slope;
  if (name == "mu") return spec.mu;
  for (const auto& [n, v] : spec.parameters)
    if (n == name) return v;
  unknown_parameter(spec, name);
}

TreeRobotSpec with_tree_parameter(const TreeRobotSpec& spec, const std::string& name,
                                  double value) {
  TreeRobotSpec s = spec;
  if (name == "g" || name == "slope" || name == "mu") {
    (name == "g" ? s.g : name == "slope" ? s.slope : s.mu) = value;
    return s;
  }
  bool found = false;
  std::vector<std::pair<std::string, double>> values = spec.parameters;
  for (auto& [n, v] : values)
    if (n == name) {
      v = value;
      found = true;
    }
  if (!found || spec.source_text.empty()) unknown_parameter(spec, name);
  s = parse_tree_model(spec.source_text, spec.source_name, values);
  s.g = spec.g;
  s.slope = spec.slope;
  s.mu = spec.mu;
  return s;
}

std::string to_json(const TreeRobotSpec& s) {
  using oj = nlohmann::ordered_json;
  auto v3 = [](const Vec3<double>& a) { return oj::array({a.x, a.y, a.z}); };
  auto m3 = [](const Mat3<double>& A) {
    return oj::array({oj::array({A(0, 0), A(0, 1), A(0, 2)}),
                      oj::array({A(1, 0), A(1, 1), A(1, 2)}),
                      oj::array({A(2, 0), A(2, 1), A(2, 2)})});
  };
  auto name_of_joint = [&](int j) { return s.bodies[j].joint_name; };
  oj j = oj::object();
  j["kind"] = "tree";
  if (!s.description.empty()) j["description"] = s.description;
  j["planar"] = s.planar;
  j["g"] = s.g;
  j["slope"] = s.slope;
  j["mu"] = s.mu;
  if (!s.parameters.empty()) {
    oj p = oj::object();
    for (const auto& [name, v] : s.parameters) p[name] = v;
    j["parameters"] = p;
  }
  oj bodies = oj::array();
  for (const auto& b : s.bodies) {
    oj o = oj::object();
    o["name"] = b.name;
    o["parent"] = b.parent < 0 ? std::string("world") : s.bodies[b.parent].name;
    oj jt = oj::object();
    jt["name"] = b.joint_name;
    jt["type"] = multibody::to_string(b.joint);
    jt["axis"] = v3(b.axis);
    jt["origin"] = v3(b.origin);
    jt["rotation"] = m3(b.rotation);
    o["joint"] = jt;
    o["mass"] = b.mass;
    o["com"] = v3(b.com);
    o["inertia"] = m3(b.inertia);
    bodies.push_back(o);
  }
  j["bodies"] = bodies;
  auto point = [&](const TreePointSpec& p, bool named) {
    oj o = oj::object();
    if (named) o["name"] = p.name;
    o["body"] = s.bodies[p.body].name;
    o["point"] = v3(p.point);
    return o;
  };
  j["stance_foot"] = point(s.stance_foot, false);
  j["swing_foot"] = point(s.swing_foot, false);
  oj falls = oj::array();
  for (const auto& p : s.fall_points) falls.push_back(point(p, true));
  j["fall_points"] = falls;
  oj springs = oj::array();
  for (const auto& sp : s.springs)
    springs.push_back({{"joint", name_of_joint(sp.joint)},
                       {"stiffness", sp.stiffness},
                       {"natural", sp.natural},
                       {"damping", sp.damping}});
  j["springs"] = springs;
  oj act = oj::array();
  for (int a : s.actuated) act.push_back(name_of_joint(a));
  j["actuated"] = act;
  oj impact = oj::object();
  oj locked = oj::array();
  for (int a : s.impact_locked) locked.push_back(name_of_joint(a));
  impact["locked"] = locked;
  if (s.relabel) impact["relabel"] = *s.relabel;
  j["impact"] = impact;
  return j.dump();
}

}  // namespace swc::io
