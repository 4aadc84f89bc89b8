// Sweep files: parsing, candidate sampling and the candidates' model files.

#include "dockplan/planner/design_sweep.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include <boost/random/sobol.hpp>
#include <fmt/format.h>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include "atomic_file.hpp"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/solver/kinematics/joint_limits_yaml.hpp"

namespace dockplan::planner {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr std::size_t kMaxCandidates = 100000;  // a sweep beyond this is a cluster campaign of sweeps
constexpr double kMaxOriginM = 100.0;           // no docking arm is larger

std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return error == std::errc{} ? std::string(buffer.data(), end) : std::string("nan");
}

// The unit a target's values are given in, by joint type.
struct TargetInfo {
  const char* key;
  SweepTarget target;
  bool angular_for_revolute;  // the value is an angle (rad) on a revolute joint, a length on a prismatic one
  bool needs_movable;
};
constexpr std::array<TargetInfo, 10> kTargets{{
    {"origin.x", SweepTarget::kOriginX, false, false},
    {"origin.y", SweepTarget::kOriginY, false, false},
    {"origin.z", SweepTarget::kOriginZ, false, false},
    {"origin.roll", SweepTarget::kOriginRoll, true, false},
    {"origin.pitch", SweepTarget::kOriginPitch, true, false},
    {"origin.yaw", SweepTarget::kOriginYaw, true, false},
    {"limit.lower", SweepTarget::kLowerLimit, true, true},
    {"limit.upper", SweepTarget::kUpperLimit, true, true},
    {"limit.velocity", SweepTarget::kVelocityLimit, true, true},
    {"limit.acceleration", SweepTarget::kAccelerationLimit, true, true},
}};

bool is_origin(SweepTarget t) { return t <= SweepTarget::kOriginYaw; }
bool is_origin_angle(SweepTarget t) { return t >= SweepTarget::kOriginRoll && t <= SweepTarget::kOriginYaw; }

// The unit (file key suffix) a target takes and the factor SI → file unit.
std::pair<std::string, double> expected_unit(SweepTarget target, bool prismatic) {
  if (is_origin(target)) return is_origin_angle(target) ? std::pair{std::string("deg"), 1.0 / kDegree} : std::pair{std::string("m"), 1.0};
  const double f = prismatic ? 1.0 : 1.0 / kDegree;
  const std::string base = prismatic ? "m" : "deg";
  switch (target) {
    case SweepTarget::kVelocityLimit: return {base + "_s", f};
    case SweepTarget::kAccelerationLimit: return {base + "_s2", f};
    default: return {base, f};
  }
}

class SweepReader {
 public:
  explicit SweepReader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw SweepError(origin_ + ": " + key + ": " + what);
  }
  [[noreturn]] void fail_value(const std::string& key, const std::string& value, const std::string& why) const {
    throw SweepError(origin_ + ": " + key + " = " + value + ": " + why);
  }
  void check_keys(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& known) const {
    if (!map.IsMap()) fail(prefix.empty() ? "<top level>" : prefix, "must be a mapping");
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (known.contains(key)) continue;
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(prefix.empty() ? key : prefix + "." + key, "unknown key (known: " + list + ")");
    }
  }
  double number(const YAML::Node& node, const std::string& key) const {
    if (!node || !node.IsScalar()) fail(key, "missing or not a number");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail_value(key, node.Scalar(), "not a number");
    }
    if (!std::isfinite(value)) fail_value(key, node.Scalar(), "must be finite");
    return value;
  }
  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node || !node.IsScalar()) fail(key, "missing or not a string");
    return node.Scalar();
  }
  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

// The base model's joints, as the URDF declares them (name → type, has <limit>).
struct BaseJoint {
  std::string type;
};

std::map<std::string, BaseJoint> read_base_joints(const std::filesystem::path& urdf) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(urdf.string().c_str()) != tinyxml2::XML_SUCCESS) {
    throw SweepError(urdf.string() + ": cannot read the base model's URDF (" + doc.ErrorStr() + ")");
  }
  std::map<std::string, BaseJoint> joints;
  const auto* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw SweepError(urdf.string() + ": no <robot> element");
  for (const auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    if (name != nullptr) joints[name] = BaseJoint{type != nullptr ? type : ""};
  }
  return joints;
}

// The mount joint: the joint whose child is the first link of the arm below the study's
// reference link, i.e. the joint whose parent is the reference link's parent side. We take the
// joint whose child is the reference link; when the reference link is the URDF's root, the
// joint whose parent it is and that is fixed.
std::string mount_joint(const std::filesystem::path& urdf, const std::string& reference_link, const SweepReader& r,
                        const std::string& key) {
  tinyxml2::XMLDocument doc;
  doc.LoadFile(urdf.string().c_str());
  const auto* robot = doc.FirstChildElement("robot");
  std::string below;
  for (const auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    const auto* child = j->FirstChildElement("child");
    const auto* parent = j->FirstChildElement("parent");
    const char* type = j->Attribute("type");
    if (child != nullptr && child->Attribute("link", reference_link.c_str())) return j->Attribute("name");
    if (parent != nullptr && parent->Attribute("link", reference_link.c_str()) && type != nullptr &&
        std::string(type) == "fixed" && below.empty()) {
      below = j->Attribute("name");
    }
  }
  if (!below.empty()) return below;
  r.fail(key, "the study's reference link '" + reference_link +
                  "' has no fixed mount joint (name the joint with `joint:` instead)");
}

std::vector<double> value_list(const YAML::Node& node, const std::string& key, const SweepReader& r) {
  std::vector<double> values;
  if (node.IsSequence()) {
    for (std::size_t k = 0; k < node.size(); ++k) values.push_back(r.number(node[k], key + "[" + std::to_string(k) + "]"));
  } else if (node.IsMap()) {
    r.check_keys(node, key, {"from", "to", "step"});
    const double from = r.number(node["from"], key + ".from");
    const double to = r.number(node["to"], key + ".to");
    const double step = r.number(node["step"], key + ".step");
    if (!(step > 0.0)) r.fail_value(key + ".step", number_text(step), "must be > 0");
    if (to < from) r.fail_value(key + ".to", number_text(to), "must be >= " + key + ".from");
    const double steps = std::floor((to - from) / step + 1e-9);
    if (steps >= static_cast<double>(kMaxCandidates)) r.fail_value(key + ".step", number_text(step), "gives too many values");
    for (long k = 0; k <= static_cast<long>(steps); ++k) values.push_back(from + step * static_cast<double>(k));
  } else {
    r.fail(key, "must be a list of numbers or {from, to, step}");
  }
  if (values.empty()) r.fail(key, "must give at least one value");
  return values;
}

// Physical bounds of one value of a parameter (SI).
void check_physical(const SweepParameter& p, double si, const std::string& key, const SweepReader& r) {
  const std::string shown = number_text(si * p.to_file_unit) + " " + p.unit;
  switch (p.target) {
    case SweepTarget::kOriginX: case SweepTarget::kOriginY: case SweepTarget::kOriginZ:
      if (std::abs(si) > kMaxOriginM) r.fail_value(key, shown, "must be within ±100 m");
      break;
    case SweepTarget::kOriginRoll: case SweepTarget::kOriginPitch: case SweepTarget::kOriginYaw:
      if (std::abs(si) > std::numbers::pi + 1e-12) r.fail_value(key, shown, "must be within ±180 deg");
      break;
    case SweepTarget::kVelocityLimit: case SweepTarget::kAccelerationLimit:
      if (!(si > 0.0)) r.fail_value(key, shown, "must be > 0");
      break;
    case SweepTarget::kLowerLimit: case SweepTarget::kUpperLimit:
      break;  // checked against the other limit per candidate
  }
}

SweepParameter read_parameter(const YAML::Node& node, const std::string& key, const SweepReader& r,
                              const std::map<std::string, BaseJoint>& joints, const DesignSweep& sweep,
                              bool sampled) {
  SweepParameter p;
  std::set<std::string> known{"joint", "mount", "origin", "limit", "name"};
  for (const char* u : {"m", "deg", "deg_s", "deg_s2", "m_s", "m_s2"}) {
    known.insert(std::string("values_") + u);
    known.insert(std::string("range_") + u);
    known.insert(std::string("bounds_") + u);
  }
  r.check_keys(node, key, known);
  if (node["joint"] && node["mount"]) r.fail(key, "give either joint or mount, not both");
  std::string component_key;
  if (node["mount"]) {
    p.joint = mount_joint(sweep.model, sweep.study.reference_link, r, key + ".mount");
    const std::string c = r.text(node["mount"], key + ".mount");
    component_key = "origin." + c;
  } else {
    p.joint = r.text(node["joint"], key + ".joint");
    if (!joints.contains(p.joint)) {
      std::string list;
      for (const auto& [name, j] : joints) list += (list.empty() ? "" : ", ") + name;
      r.fail_value(key + ".joint", p.joint, "no such joint in " + sweep.model.string() + " (joints: " + list + ")");
    }
    if (node["origin"] && node["limit"]) r.fail(key, "give either origin or limit, not both");
    if (node["origin"]) component_key = "origin." + r.text(node["origin"], key + ".origin");
    else if (node["limit"]) component_key = "limit." + r.text(node["limit"], key + ".limit");
    else r.fail(key, "needs origin: x|y|z|roll|pitch|yaw or limit: lower|upper|velocity|acceleration");
  }
  const TargetInfo* info = nullptr;
  for (const auto& t : kTargets) if (component_key == t.key) info = &t;
  if (info == nullptr) {
    const bool origin = component_key.starts_with("origin.");
    r.fail_value(key + (origin ? (node["mount"] ? ".mount" : ".origin") : ".limit"), component_key.substr(component_key.find('.') + 1),
                 origin ? "must be x, y, z, roll, pitch or yaw" : "must be lower, upper, velocity or acceleration");
  }
  p.target = info->target;
  const std::string type = joints.at(p.joint).type;
  const bool prismatic = type == "prismatic";
  if (info->needs_movable && type != "revolute" && type != "prismatic" && type != "continuous") {
    r.fail_value(key + ".joint", p.joint, "is a " + type + " joint: it has no " + component_key.substr(6) + " limit");
  }
  if (type == "continuous" && (p.target == SweepTarget::kLowerLimit || p.target == SweepTarget::kUpperLimit)) {
    r.fail_value(key + ".joint", p.joint, "is continuous: it has no position limits to vary");
  }
  const auto [unit, factor] = expected_unit(p.target, prismatic);
  p.unit = unit;
  p.to_file_unit = factor;
  p.name = node["name"] ? r.text(node["name"], key + ".name") : p.joint + "." + component_key + "_" + unit;

  // Exactly one values key, in the target's unit.
  std::string given;
  for (const auto& entry : node) {
    const std::string k = entry.first.as<std::string>();
    if (k.starts_with("values_") || k.starts_with("range_") || k.starts_with("bounds_")) {
      if (!given.empty()) r.fail(key, "give one of values_*, range_*, bounds_* (got " + given + " and " + k + ")");
      given = k;
    }
  }
  const std::string want = sampled ? "bounds_" + unit : "values_" + unit + " or range_" + unit;
  if (given.empty()) r.fail(key, "needs " + want);
  const std::string suffix = given.substr(given.find('_') + 1);
  if (suffix != unit) r.fail(key + "." + given, "this parameter is in " + unit + ": use " + want);
  if (sampled != given.starts_with("bounds_")) {
    r.fail(key + "." + given, sampled ? "sobol and latin_hypercube sampling need " + want
                                      : "grid sampling needs " + want + " (bounds_ are for sobol / latin_hypercube)");
  }
  const std::string vkey = key + "." + given;
  if (sampled) {
    const auto b = value_list(node[given], vkey, r);
    if (b.size() != 2 || !(b[0] < b[1])) r.fail(vkey, "must be [lower, upper] with lower < upper");
    p.lower = b[0] / factor;
    p.upper = b[1] / factor;
    check_physical(p, p.lower, vkey + "[0]", r);
    check_physical(p, p.upper, vkey + "[1]", r);
  } else {
    for (const double v : value_list(node[given], vkey, r)) p.values.push_back(v / factor);
    for (std::size_t k = 0; k < p.values.size(); ++k) check_physical(p, p.values[k], vkey + "[" + std::to_string(k) + "]", r);
  }
  return p;
}

// Points in [0, 1)^d.
std::vector<std::vector<double>> unit_points(SweepSampling sampling, std::size_t d, int count, std::uint64_t seed) {
  std::vector<std::vector<double>> points(static_cast<std::size_t>(count), std::vector<double>(d));
  if (sampling == SweepSampling::kSobol) {
    boost::random::sobol engine(d);
    engine.discard(seed * d);  // skip `seed` points: 0 starts at the origin
    const double scale = 1.0 / (static_cast<double>(engine.max()) + 1.0);
    for (auto& p : points) for (auto& x : p) x = static_cast<double>(engine()) * scale;
    return points;
  }
  // Latin hypercube: stratum k of n in each dimension exactly once, strata permuted per dimension
  // by Fisher–Yates over mt19937_64 (fully specified by the standard, so the same on every
  // machine), a uniform jitter inside the stratum.
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const auto n = static_cast<std::size_t>(count);
  for (std::size_t dim = 0; dim < d; ++dim) {
    std::vector<std::size_t> strata(n);
    for (std::size_t k = 0; k < n; ++k) strata[k] = k;
    for (std::size_t k = n - 1; k > 0; --k) std::swap(strata[k], strata[rng() % (k + 1)]);
    for (std::size_t k = 0; k < n; ++k) points[k][dim] = (static_cast<double>(strata[k]) + uniform()) / static_cast<double>(n);
  }
  return points;
}

void make_candidates(DesignSweep* sweep, const SweepReader& r) {
  const auto& ps = sweep->parameters;
  if (sweep->sampling == SweepSampling::kGrid) {
    std::size_t total = 1;
    for (const auto& p : ps) {
      total *= p.values.size();
      if (total > kMaxCandidates) r.fail("parameters", "the grid has more than " + std::to_string(kMaxCandidates) + " candidates");
    }
    for (std::size_t c = 0; c < total; ++c) {
      std::vector<double> row(ps.size());
      std::size_t rest = c;
      for (std::size_t k = ps.size(); k-- > 0;) {
        row[k] = ps[k].values[rest % ps[k].values.size()];
        rest /= ps[k].values.size();
      }
      sweep->candidates.push_back(std::move(row));
    }
    return;
  }
  for (const auto& u : unit_points(sweep->sampling, ps.size(), sweep->count, sweep->seed)) {
    std::vector<double> row(ps.size());
    for (std::size_t k = 0; k < ps.size(); ++k) row[k] = ps[k].lower + u[k] * (ps[k].upper - ps[k].lower);
    sweep->candidates.push_back(std::move(row));
  }
}

std::filesystem::path beside(const std::filesystem::path& file, const std::filesystem::path& relative) {
  return relative.is_absolute() ? relative : file.parent_path() / relative;
}

// The position limits a candidate gives each joint whose lower or upper limit is varied must
// stay ordered.
void check_limit_order(const DesignSweep& sweep, const SweepReader& r) {
  tinyxml2::XMLDocument doc;
  doc.LoadFile(sweep.model.string().c_str());
  for (std::size_t c = 0; c < sweep.candidates.size(); ++c) {
    std::map<std::string, std::pair<double, double>> limits;
    for (std::size_t k = 0; k < sweep.parameters.size(); ++k) {
      const auto& p = sweep.parameters[k];
      if (p.target != SweepTarget::kLowerLimit && p.target != SweepTarget::kUpperLimit) continue;
      if (!limits.contains(p.joint)) {
        double lo = 0.0, hi = 0.0;
        for (const auto* j = doc.FirstChildElement("robot")->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
          if (!j->Attribute("name", p.joint.c_str())) continue;
          if (const auto* l = j->FirstChildElement("limit")) lo = l->DoubleAttribute("lower"), hi = l->DoubleAttribute("upper");
        }
        limits[p.joint] = {lo, hi};
      }
      (p.target == SweepTarget::kLowerLimit ? limits[p.joint].first : limits[p.joint].second) = sweep.candidates[c][k];
    }
    for (const auto& [joint, l] : limits) {
      if (!(l.first < l.second)) {
        r.fail("parameters", "candidate " + candidate_id(c) + " gives joint " + joint + " lower limit " +
                                 number_text(l.first) + " >= upper limit " + number_text(l.second) + " (SI)");
      }
    }
  }
}

}  // namespace

std::string candidate_id(std::size_t index) { return fmt::format("c{:04}", index); }

DesignSweep load_sweep(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SweepError(path.string() + ": no such file");
  std::stringstream bytes;
  bytes << in.rdbuf();
  const SweepReader r(path.string());
  YAML::Node root;
  try {
    root = YAML::Load(bytes.str());
  } catch (const YAML::Exception& e) {
    throw SweepError(path.string() + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  r.check_keys(root, "", {"name", "model", "study", "parameters", "sampling", "objective", "cost"});
  DesignSweep sweep;
  sweep.file = path;
  sweep.sha256 = sha256_hex(bytes.str());
  sweep.name = root["name"] ? r.text(root["name"], "name") : path.stem().string();
  sweep.model = beside(path, r.text(root["model"], "model"));
  if (!std::filesystem::is_regular_file(sweep.model)) r.fail_value("model", sweep.model.string(), "no such file");
  sweep.study_file = beside(path, r.text(root["study"], "study"));
  sweep.study = load_study(sweep.study_file);

  if (const auto s = root["sampling"]) {
    r.check_keys(s, "sampling", {"method", "count", "seed"});
    const std::string method = r.text(s["method"], "sampling.method");
    if (method == "grid") sweep.sampling = SweepSampling::kGrid;
    else if (method == "sobol") sweep.sampling = SweepSampling::kSobol;
    else if (method == "latin_hypercube") sweep.sampling = SweepSampling::kLatinHypercube;
    else r.fail_value("sampling.method", method, "must be grid, sobol or latin_hypercube");
    if (sweep.sampling != SweepSampling::kGrid) {
      const double count = r.number(s["count"], "sampling.count");
      if (count < 1 || count > static_cast<double>(kMaxCandidates) || count != std::floor(count)) {
        r.fail_value("sampling.count", number_text(count), "must be a whole number in 1 … " + std::to_string(kMaxCandidates));
      }
      sweep.count = static_cast<int>(count);
      if (s["seed"]) {
        const double seed = r.number(s["seed"], "sampling.seed");
        if (seed < 0 || seed != std::floor(seed) || seed > 1e15) r.fail_value("sampling.seed", number_text(seed), "must be a whole number >= 0");
        sweep.seed = static_cast<std::uint64_t>(seed);
      }
    } else if (s["count"] || s["seed"]) {
      r.fail("sampling", "count and seed are for sobol and latin_hypercube only");
    }
  }
  if (root["objective"]) {
    const std::string o = r.text(root["objective"], "objective");
    if (o == "inscribed") sweep.objective = SweepObjective::kInscribed;
    else if (o == "mec") sweep.objective = SweepObjective::kMec;
    else r.fail_value("objective", o, "must be inscribed or mec");
  }
  if (root["cost"]) {
    const std::string c = r.text(root["cost"], "cost");
    if (c == "link_length_m") sweep.cost = SweepCost::kLinkLength;
    else if (c == "joint_speed_sum") sweep.cost = SweepCost::kJointSpeedSum;
    else r.fail_value("cost", c, "must be link_length_m or joint_speed_sum");
  }

  const auto joints = read_base_joints(sweep.model);
  const auto params = root["parameters"];
  if (!params || !params.IsSequence() || params.size() == 0) r.fail("parameters", "must be a non-empty list");
  std::set<std::string> names;
  for (std::size_t k = 0; k < params.size(); ++k) {
    const std::string key = "parameters[" + std::to_string(k) + "]";
    auto p = read_parameter(params[k], key, r, joints, sweep, sweep.sampling != SweepSampling::kGrid);
    if (!names.insert(p.name).second) r.fail_value(key + ".name", p.name, "names a column twice");
    for (const auto& q : sweep.parameters) {
      if (q.joint == p.joint && q.target == p.target) r.fail(key, "varies " + p.name + " a second time");
    }
    if (p.target == SweepTarget::kAccelerationLimit && !solver::find_joint_limits_yaml(sweep.model)) {
      r.fail(key, "varies an acceleration limit, but " + sweep.model.string() + " has no joint_limits.yaml beside it");
    }
    sweep.parameters.push_back(std::move(p));
  }
  make_candidates(&sweep, r);
  check_limit_order(sweep, r);
  return sweep;
}

namespace {

void set_triplet(tinyxml2::XMLElement* origin, const char* attribute, int component, double value) {
  double v[3] = {0.0, 0.0, 0.0};
  if (const char* text = origin->Attribute(attribute)) {
    std::istringstream in(text);
    in >> v[0] >> v[1] >> v[2];
  }
  v[component] = value;
  origin->SetAttribute(attribute, (number_text(v[0]) + " " + number_text(v[1]) + " " + number_text(v[2])).c_str());
}

tinyxml2::XMLElement* child_or_new(tinyxml2::XMLDocument& doc, tinyxml2::XMLElement* parent, const char* name) {
  if (auto* e = parent->FirstChildElement(name)) return e;
  return parent->InsertEndChild(doc.NewElement(name))->ToElement();
}

}  // namespace

std::filesystem::path write_candidate_model(const DesignSweep& sweep, std::size_t index,
                                            const std::filesystem::path& dir) {
  const auto& values = sweep.candidates.at(index);
  tinyxml2::XMLDocument urdf;
  if (urdf.LoadFile(sweep.model.string().c_str()) != tinyxml2::XML_SUCCESS) {
    throw SweepError(sweep.model.string() + ": cannot read (" + std::string(urdf.ErrorStr()) + ")");
  }
  const auto limits_file = solver::find_joint_limits_yaml(sweep.model);
  YAML::Node limits = limits_file ? YAML::LoadFile(limits_file->string()) : YAML::Node();

  auto* robot = urdf.FirstChildElement("robot");
  for (std::size_t k = 0; k < sweep.parameters.size(); ++k) {
    const auto& p = sweep.parameters[k];
    tinyxml2::XMLElement* joint = nullptr;
    for (auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
      if (j->Attribute("name", p.joint.c_str())) joint = j;
    }
    const double v = values[k];
    const int t = static_cast<int>(p.target);
    if (is_origin(p.target)) {
      auto* origin = child_or_new(urdf, joint, "origin");
      if (is_origin_angle(p.target)) set_triplet(origin, "rpy", t - static_cast<int>(SweepTarget::kOriginRoll), v);
      else set_triplet(origin, "xyz", t, v);
      continue;
    }
    auto* limit = child_or_new(urdf, joint, "limit");
    switch (p.target) {
      case SweepTarget::kLowerLimit: limit->SetAttribute("lower", number_text(v).c_str()); break;
      case SweepTarget::kUpperLimit: limit->SetAttribute("upper", number_text(v).c_str()); break;
      case SweepTarget::kVelocityLimit:
        limit->SetAttribute("velocity", number_text(v).c_str());
        // A joint_limits.yaml velocity overrides the URDF's (MoveIt): change it there too.
        if (limits && limits["joint_limits"][p.joint]["max_velocity"]) limits["joint_limits"][p.joint]["max_velocity"] = v;
        break;
      case SweepTarget::kAccelerationLimit:
        limits["joint_limits"][p.joint]["has_acceleration_limits"] = true;
        limits["joint_limits"][p.joint]["max_acceleration"] = v;
        break;
      default: break;
    }
  }
  std::filesystem::create_directories(dir);
  const std::string stem = sweep.model.stem().string();
  const auto urdf_path = dir / (stem + ".urdf");
  tinyxml2::XMLPrinter printer;
  urdf.Print(&printer);
  internal::write_file_atomically(urdf_path, [&](std::ostream& out) { out << printer.CStr(); });
  if (limits_file) {
    YAML::Emitter emitter;
    emitter.SetDoublePrecision(17);
    emitter << limits;
    internal::write_file_atomically(dir / limits_file->filename(), [&](std::ostream& out) { out << emitter.c_str() << "\n"; });
  }
  auto srdf = sweep.model;
  srdf.replace_extension(".srdf");
  if (std::filesystem::is_regular_file(srdf)) internal::copy_file_atomically(srdf, dir / srdf.filename());
  return urdf_path;
}

}  // namespace dockplan::planner
