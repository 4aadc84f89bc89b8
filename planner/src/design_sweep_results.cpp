// Sweep candidates analysed, their results, the Pareto front, the output files, shards and merge.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "xml_text.hpp"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/planner/cached_analysis.hpp"
#include "dockplan/planner/design_sweep.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {
namespace {

constexpr const char* kSweepFormat = "dockplan.sweep/1";
constexpr const char* kShardFormat = "dockplan.sweep-shard/1";

std::string_view sampling_name(SweepSampling s) {
  switch (s) {
    case SweepSampling::kGrid: return "grid";
    case SweepSampling::kSobol: return "sobol";
    case SweepSampling::kLatinHypercube: return "latin_hypercube";
  }
  return "grid";
}
std::string_view cost_name(SweepCost c) { return c == SweepCost::kLinkLength ? "link_length_m" : "joint_speed_sum"; }
std::string_view objective_name(SweepObjective o) { return o == SweepObjective::kMec ? "mec" : "inscribed"; }

double sweep_cost(const DesignSweep& sweep, const solver::KinematicChain& chain) {
  double cost = 0.0;
  if (sweep.cost == SweepCost::kJointSpeedSum) {
    for (const auto& j : chain.joints()) cost += j.limits.velocity;
    return cost;
  }
  // The arm's links: from each movable joint to the next and from the last to the tip. The
  // first joint's offset from the chain root is the mount, not a link.
  for (std::size_t k = 1; k < chain.joints().size(); ++k) cost += chain.joints()[k].X_PJ.translation().norm();
  return cost + chain.X_LT().translation().norm();
}

CandidateResult summarise(const DesignSweep& sweep, std::size_t index, const Analysis& analysis,
                          const solver::KinematicChain& chain) {
  CandidateResult r;
  r.index = index;
  r.values = sweep.candidates.at(index);
  r.model_sha256 = analysis.model_sha256;
  r.mec_worst_m = r.inscribed_worst_m = std::numeric_limits<double>::infinity();
  for (const auto& d : analysis.directions) {
    CandidateDirection c;
    c.direction = d.direction;
    c.feasible_paths = d.feasible.count;
    c.guaranteed_paths = d.guaranteed.count;
    c.mec_offset_m = d.mec ? d.mec->guaranteed_offset_m : 0.0;
    c.inscribed_offset_m = d.inscribed ? d.inscribed->guaranteed_offset_m : 0.0;
    for (const double m : d.metric_mps) c.best_metric_mps = std::max(c.best_metric_mps, m);
    r.feasible_paths += c.feasible_paths;
    r.mec_worst_m = std::min(r.mec_worst_m, c.mec_offset_m);
    r.inscribed_worst_m = std::min(r.inscribed_worst_m, c.inscribed_offset_m);
    r.mec_mean_m += c.mec_offset_m;
    r.inscribed_mean_m += c.inscribed_offset_m;
    r.best_metric_mps = std::max(r.best_metric_mps, c.best_metric_mps);
    r.directions.push_back(c);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, r.directions.size()));
  r.mec_mean_m /= n;
  r.inscribed_mean_m /= n;
  if (r.directions.empty()) r.mec_worst_m = r.inscribed_worst_m = 0.0;
  r.cost = sweep_cost(sweep, chain);
  return r;
}

}  // namespace

CandidateResult analyze_candidate(const DesignSweep& sweep, std::size_t index, const std::filesystem::path& out,
                                  const CandidateOptions& options) {
  const auto dir = out / "candidates" / candidate_id(index);
  const auto urdf = write_candidate_model(sweep, index, dir);
  const ModelFiles files = find_model_files(urdf);
  solver::ChainOptions chain_options;
  chain_options.root_link = sweep.study.root_link;
  chain_options.tip_link = sweep.study.tip_link;
  const auto chain = solver::KinematicChain::FromUrdfFile(files.urdf, chain_options);
  AnalysisOptions analysis_options;
  analysis_options.threads = options.threads;
  const AnalysisCache cache;
  CachedAnalysisOutcome outcome;
  const Analysis analysis = analyze_cached(chain, files, sweep.study, analysis_options, options.use_cache ? &cache : nullptr,
                                           dir / "analysis", &outcome);
  if (options.progress) options.progress(candidate_id(index) + (outcome.restored ? ": reused the cached analysis" : ": analysed"));
  return summarise(sweep, index, analysis, chain);
}

nlohmann::json candidate_result_to_json(const DesignSweep& sweep, const CandidateResult& r) {
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t k = 0; k < sweep.parameters.size(); ++k) {
    values[sweep.parameters[k].name] = r.values.at(k) * sweep.parameters[k].to_file_unit;
  }
  nlohmann::json directions = nlohmann::json::array();
  for (const auto& d : r.directions) {
    directions.push_back({{"heading_deg", d.direction.heading_deg},
                          {"pitch_deg", d.direction.pitch_deg},
                          {"feasible_paths", d.feasible_paths},
                          {"guaranteed_paths", d.guaranteed_paths},
                          {"mec_offset_m", d.mec_offset_m},
                          {"inscribed_offset_m", d.inscribed_offset_m},
                          {"best_metric_mps", d.best_metric_mps}});
  }
  return {{"id", candidate_id(r.index)},
          {"index", r.index},
          {"parameters", values},
          {"values_si", r.values},
          {"model_sha256", r.model_sha256},
          {"feasible_paths", r.feasible_paths},
          {"guaranteed_offset_m",
           {{"mec", {{"worst", r.mec_worst_m}, {"mean", r.mec_mean_m}}},
            {"inscribed", {{"worst", r.inscribed_worst_m}, {"mean", r.inscribed_mean_m}}}}},
          {"best_metric_mps", r.best_metric_mps},
          {"cost", r.cost},
          {"directions", directions}};
}

CandidateResult candidate_result_from_json(const DesignSweep& sweep, const nlohmann::json& j, const std::string& origin) {
  try {
    CandidateResult r;
    r.index = j.at("index").get<std::size_t>();
    if (r.index >= sweep.candidates.size()) {
      throw SweepError(origin + ": index = " + std::to_string(r.index) + ": the sweep has " +
                       std::to_string(sweep.candidates.size()) + " candidates");
    }
    r.values = j.at("values_si").get<std::vector<double>>();
    if (r.values != sweep.candidates[r.index]) {
      throw SweepError(origin + ": " + candidate_id(r.index) + ": values_si differ from the sweep file's candidate");
    }
    r.model_sha256 = j.at("model_sha256").get<std::string>();
    r.feasible_paths = j.at("feasible_paths").get<int>();
    const auto& g = j.at("guaranteed_offset_m");
    r.mec_worst_m = g.at("mec").at("worst").get<double>();
    r.mec_mean_m = g.at("mec").at("mean").get<double>();
    r.inscribed_worst_m = g.at("inscribed").at("worst").get<double>();
    r.inscribed_mean_m = g.at("inscribed").at("mean").get<double>();
    r.best_metric_mps = j.at("best_metric_mps").get<double>();
    r.cost = j.at("cost").get<double>();
    for (const auto& d : j.at("directions")) {
      CandidateDirection c;
      c.direction.heading_deg = d.at("heading_deg").get<double>();
      c.direction.pitch_deg = d.at("pitch_deg").get<double>();
      c.feasible_paths = d.at("feasible_paths").get<int>();
      c.guaranteed_paths = d.at("guaranteed_paths").get<int>();
      c.mec_offset_m = d.at("mec_offset_m").get<double>();
      c.inscribed_offset_m = d.at("inscribed_offset_m").get<double>();
      c.best_metric_mps = d.at("best_metric_mps").get<double>();
      r.directions.push_back(c);
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw SweepError(origin + ": malformed candidate result (" + std::string(e.what()) + ")");
  }
}

std::vector<std::size_t> pareto_front(const std::vector<CandidateResult>& results, SweepObjective objective) {
  std::vector<std::size_t> order(results.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  // Ascending cost, then descending objective: a candidate is on the front when its objective
  // beats every cheaper-or-equal candidate's seen so far.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (results[a].cost != results[b].cost) return results[a].cost < results[b].cost;
    if (results[a].objective(objective) != results[b].objective(objective)) {
      return results[a].objective(objective) > results[b].objective(objective);
    }
    return a < b;
  });
  std::vector<std::size_t> front;
  double best = -std::numeric_limits<double>::infinity();
  for (const std::size_t k : order) {
    const double o = results[k].objective(objective);
    if (o > best) {
      front.push_back(k);
      best = o;
    }
  }
  return front;
}

std::size_t best_candidate(const std::vector<CandidateResult>& results, SweepObjective objective) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < results.size(); ++k) {
    const double a = results[k].objective(objective), b = results[best].objective(objective);
    if (a > b || (a == b && results[k].cost < results[best].cost)) best = k;
  }
  return best;
}

namespace {

nlohmann::json sweep_header(const DesignSweep& sweep) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const auto& p : sweep.parameters) {
    nlohmann::json entry{{"name", p.name}, {"joint", p.joint}, {"unit", p.unit}};
    if (sweep.sampling == SweepSampling::kGrid) {
      std::vector<double> shown;
      for (const double v : p.values) shown.push_back(v * p.to_file_unit);
      entry["values"] = shown;
    } else {
      entry["bounds"] = {p.lower * p.to_file_unit, p.upper * p.to_file_unit};
    }
    parameters.push_back(entry);
  }
  return {{"format", kSweepFormat},
          {"name", sweep.name},
          {"sweep_sha256", sweep.sha256},
          {"base_model", {{"file", sweep.model.filename().string()}, {"sha256", file_sha256(sweep.model)}}},
          {"study", study_to_json(sweep.study)},
          {"sampling", {{"method", sampling_name(sweep.sampling)}, {"count", sweep.candidates.size()}, {"seed", sweep.seed}}},
          {"objective", objective_name(sweep.objective)},
          {"cost", cost_name(sweep.cost)},
          {"parameters", parameters}};
}

std::string number_text(double v) {
  return nlohmann::json(v).dump();
}

std::string csv_text(const DesignSweep& sweep, const std::vector<CandidateResult>& results,
                     const std::vector<bool>& on_front) {
  std::ostringstream out;
  out << "id";
  for (const auto& p : sweep.parameters) out << "," << p.name;
  out << ",feasible_paths,inscribed_worst_m,inscribed_mean_m,mec_worst_m,mec_mean_m,best_metric_mps,"
      << cost_name(sweep.cost) << ",on_front\n";
  for (const auto& r : results) {
    out << candidate_id(r.index);
    for (std::size_t k = 0; k < sweep.parameters.size(); ++k) out << "," << number_text(r.values[k] * sweep.parameters[k].to_file_unit);
    out << "," << r.feasible_paths << "," << number_text(r.inscribed_worst_m) << "," << number_text(r.inscribed_mean_m)
        << "," << number_text(r.mec_worst_m) << "," << number_text(r.mec_mean_m) << ","
        << number_text(r.best_metric_mps) << "," << number_text(r.cost) << "," << (on_front[r.index] ? 1 : 0) << "\n";
  }
  return out.str();
}

// Ticks at a 1-2-5 spacing covering [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double span = std::max(hi - lo, 1e-9);
  const double raw = span / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / p < 2 ? 2 * p : raw / p < 5 ? 5 * p : 10 * p;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(std::abs(v) < 1e-12 ? 0.0 : v);
  return t;
}

std::string svg_text(const DesignSweep& sweep, const std::vector<CandidateResult>& results,
                     const std::vector<std::size_t>& front, std::size_t best) {
  constexpr double W = 640, H = 440, L = 80, R = 20, T = 50, B = 60;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y1 = 0.0;
  for (const auto& r : results) {
    x0 = std::min(x0, r.cost), x1 = std::max(x1, r.cost), y1 = std::max(y1, r.objective(sweep.objective));
  }
  if (!(x1 > x0)) x0 -= 0.5, x1 += 0.5;
  const double pad = 0.05 * (x1 - x0);
  x0 -= pad, x1 += pad;
  y1 = y1 > 0 ? 1.1 * y1 : 1.0;
  auto X = [&](double v) { return L + (v - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double v) { return H - B - v / y1 * (H - T - B); };
  std::ostringstream s;
  auto grid_line = [&s](double xa, double ya, double xb, double yb) {
    s << "<line x1=\"" << xa << "\" y1=\"" << ya << "\" x2=\"" << xb << "\" y2=\"" << yb << "\" stroke=\"#ccc\"/>";
  };
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << L << "\" y=\"20\" font-size=\"14\">" << internal::xml_text(sweep.name) << ": guaranteed offset ("
    << objective_name(sweep.objective) << ", worst direction) vs " << cost_name(sweep.cost) << "</text>\n";
  s << "<text x=\"" << L << "\" y=\"38\" fill=\"#555\">" << results.size()
    << " candidates; Pareto front in red, best design circled</text>\n";
  for (const double t : ticks(x0, x1)) {
    grid_line(X(t), T, X(t), H - B);
    s << "<text x=\"" << X(t) << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << number_text(std::round(t * 1e6) / 1e6) << "</text>\n";
  }
  for (const double t : ticks(0.0, y1)) {
    grid_line(L, Y(t), W - R, Y(t));
    s << "<text x=\"" << L - 6 << "\" y=\"" << Y(t) + 4 << "\" text-anchor=\"end\">" << number_text(std::round(t * 1e6) / 1e6) << "</text>\n";
  }
  const std::string x_label = sweep.cost == SweepCost::kLinkLength ? "total link length (m)" : "sum of joint velocity limits (rad/s)";
  s << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">" << x_label << "</text>\n";
  s << "<text transform=\"translate(20," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">guaranteed offset (m)</text>\n";
  s << "<polyline fill=\"none\" stroke=\"#c00\" stroke-width=\"1.5\" points=\"";
  for (const std::size_t k : front) s << X(results[k].cost) << "," << Y(results[k].objective(sweep.objective)) << " ";
  s << "\"/>\n";
  std::vector<bool> on_front(results.size(), false);
  for (const std::size_t k : front) on_front[k] = true;
  for (const auto& r : results) {
    s << "<circle cx=\"" << X(r.cost) << "\" cy=\"" << Y(r.objective(sweep.objective)) << "\" r=\"4\" fill=\""
      << (on_front[r.index] ? "#c00" : "#4477aa") << "\"><title>" << candidate_id(r.index) << "</title></circle>\n";
  }
  const auto& b = results[best];
  s << "<circle cx=\"" << X(b.cost) << "\" cy=\"" << Y(b.objective(sweep.objective))
    << "\" r=\"9\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
  s << "<text x=\"" << X(b.cost) + 12 << "\" y=\"" << Y(b.objective(sweep.objective)) - 8 << "\">best: " << candidate_id(best) << "</text>\n";
  s << "</svg>\n";
  return s.str();
}

void copy_folder(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::filesystem::remove_all(to);
  std::filesystem::create_directories(to);
  for (const auto& entry : std::filesystem::recursive_directory_iterator(from)) {
    const auto target = to / std::filesystem::relative(entry.path(), from);
    if (entry.is_directory()) std::filesystem::create_directories(target);
    else internal::copy_file_atomically(entry.path(), target);
  }
}

}  // namespace

void write_sweep_outputs(const DesignSweep& sweep, const std::vector<CandidateResult>& results,
                         const std::filesystem::path& out) {
  if (results.size() != sweep.candidates.size()) {
    throw SweepError("write_sweep_outputs: " + std::to_string(results.size()) + " results for " +
                     std::to_string(sweep.candidates.size()) + " candidates");
  }
  for (std::size_t k = 0; k < results.size(); ++k) {
    if (results[k].index != k) throw SweepError("write_sweep_outputs: result " + std::to_string(k) + " is " + candidate_id(results[k].index));
  }
  const auto front = pareto_front(results, sweep.objective);
  const std::size_t best = best_candidate(results, sweep.objective);
  std::vector<bool> on_front(results.size(), false);
  nlohmann::json front_ids = nlohmann::json::array();
  for (const std::size_t k : front) on_front[k] = true, front_ids.push_back(candidate_id(k));

  nlohmann::json doc = sweep_header(sweep);
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& r : results) candidates.push_back(candidate_result_to_json(sweep, r));
  doc["candidates"] = candidates;
  doc["pareto_front"] = front_ids;
  doc["best"] = candidate_id(best);
  std::filesystem::create_directories(out);
  internal::write_file_atomically(out / "sweep.json", [&](std::ostream& o) { o << doc.dump(1) << "\n"; });
  internal::write_file_atomically(out / "sweep.csv", [&](std::ostream& o) { o << csv_text(sweep, results, on_front); });
  internal::write_file_atomically(out / "sweep.svg", [&](std::ostream& o) { o << svg_text(sweep, results, front, best); });
  copy_folder(out / "candidates" / candidate_id(best), out / "best");
}

SweepShard parse_shard(std::string_view text, std::string_view flag) {
  const auto slash = text.find('/');
  auto bad = [&](const std::string& why) -> SweepError {
    return SweepError(std::string(flag) + " = " + std::string(text) + ": " + why);
  };
  if (slash == std::string_view::npos) throw bad("must be K/N, e.g. 3/8");
  SweepShard s;
  try {
    std::size_t used = 0;
    s.k = std::stoi(std::string(text.substr(0, slash)), &used);
    if (used != slash) throw bad("K is not a whole number");
    const std::string n(text.substr(slash + 1));
    s.n = std::stoi(n, &used);
    if (used != n.size()) throw bad("N is not a whole number");
  } catch (const std::logic_error&) {
    throw bad("must be K/N with whole numbers");
  }
  if (s.n < 1) throw bad("N must be >= 1");
  if (s.k < 1 || s.k > s.n) throw bad("K must be in 1 … N");
  return s;
}

std::vector<std::size_t> shard_candidates(const DesignSweep& sweep, SweepShard shard) {
  std::vector<std::size_t> mine;
  for (std::size_t c = static_cast<std::size_t>(shard.k - 1); c < sweep.candidates.size(); c += static_cast<std::size_t>(shard.n)) {
    mine.push_back(c);
  }
  return mine;
}

std::string shard_file_name(SweepShard shard) {
  return fmt::format("shard-{:04}-of-{:04}.json", shard.k, shard.n);
}

void write_shard(const DesignSweep& sweep, SweepShard shard, const std::vector<CandidateResult>& results,
                 const std::filesystem::path& out) {
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& r : results) candidates.push_back(candidate_result_to_json(sweep, r));
  const nlohmann::json doc{{"format", kShardFormat},
                           {"sweep_file", std::filesystem::absolute(sweep.file).lexically_normal().string()},
                           {"sweep_sha256", sweep.sha256},
                           {"shard", shard.k},
                           {"of", shard.n},
                           {"candidates", candidates}};
  std::filesystem::create_directories(out / "shards");
  internal::write_file_atomically(out / "shards" / shard_file_name(shard), [&](std::ostream& o) { o << doc.dump(1) << "\n"; });
}

std::pair<DesignSweep, std::vector<CandidateResult>> merge_shards(const std::filesystem::path& out) {
  const auto folder = out / "shards";
  if (!std::filesystem::is_directory(folder)) throw SweepError(folder.string() + ": no such folder (no shard has run)");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw SweepError(folder.string() + ": no shard files");
  std::optional<DesignSweep> sweep;
  std::map<std::size_t, std::pair<CandidateResult, std::string>> seen;
  for (const auto& f : files) {
    nlohmann::json doc;
    try {
      std::ifstream in(f);
      doc = nlohmann::json::parse(in);
      if (doc.at("format") != kShardFormat) throw SweepError(f.string() + ": format is not " + std::string(kShardFormat));
    } catch (const nlohmann::json::exception& e) {
      throw SweepError(f.string() + ": malformed shard file (" + std::string(e.what()) + ")");
    }
    const std::string sha = doc.at("sweep_sha256").get<std::string>();
    if (!sweep) {
      sweep = load_sweep(doc.at("sweep_file").get<std::string>());
      if (sweep->sha256 != sha) {
        throw SweepError(f.string() + ": sweep_sha256 = " + sha + ", but " + sweep->file.string() + " now hashes to " +
                         sweep->sha256 + " (the sweep file changed after the shards ran)");
      }
    } else if (sha != sweep->sha256) {
      throw SweepError(f.string() + ": sweep_sha256 = " + sha + ": another sweep than " + files.front().string() + "'s");
    }
    for (const auto& c : doc.at("candidates")) {
      auto r = candidate_result_from_json(*sweep, c, f.string());
      const std::size_t index = r.index;
      if (seen.contains(index)) {
        throw SweepError(f.string() + ": candidate " + candidate_id(index) + " is also in " + seen.at(index).second +
                         " (duplicated shard?)");
      }
      seen.emplace(index, std::pair{std::move(r), f.string()});
    }
  }
  std::vector<CandidateResult> results;
  for (std::size_t c = 0; c < sweep->candidates.size(); ++c) {
    if (!seen.contains(c)) {
      throw SweepError(folder.string() + ": candidate " + candidate_id(c) + " is in no shard (a shard missing or failed?)");
    }
    results.push_back(std::move(seen.at(c).first));
  }
  return {std::move(*sweep), std::move(results)};
}

}  // namespace dockplan::planner
