// dockplan sim-sweep: the paper's Fig. 8 reproduced — one lab scenario run over a list of lateral
// velocities and repetitions for several controller set-ups (e.g. paper-like vs dockplan). Prints a
// table of MAE of the tracking error per set-up and speed (and which runs docked) and writes
// sweep.csv and sweep.svg.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/hardware/scenario.hpp"
#include "lab_simulation.hpp"
#include "model_paths.hpp"

namespace dockplan::apps {
namespace {

struct Setup {
  std::string name;
  std::string preset;
  double rate_hz = 100.0;
  bool zero_order_hold = false;
  bool position_only = false;
  bool delay_compensation = true;
  double prediction_filter_s = std::nan("");
};

struct Sweep {
  std::filesystem::path scenario;
  std::vector<double> lateral_velocities_mps;
  int repetitions = 1;
  double drift_centre_s = std::nan("");
  std::vector<Setup> setups;
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& key, const std::string& why) {
  throw std::invalid_argument(file.string() + ": " + key + ": " + why);
}

void check_keys(const std::filesystem::path& file, const YAML::Node& map, const std::string& prefix,
                const std::set<std::string>& known) {
  if (!map.IsMap()) fail(file, prefix.empty() ? "<top level>" : prefix, "must be a mapping");
  for (const auto& e : map) {
    const std::string key = e.first.as<std::string>();
    if (!known.contains(key)) fail(file, prefix.empty() ? key : prefix + "." + key, "unknown key");
  }
}

double number(const std::filesystem::path& file, const YAML::Node& node, const std::string& key) {
  try {
    const double v = node.as<double>();
    if (std::isfinite(v)) return v;
  } catch (const YAML::Exception&) {
  }
  fail(file, key, "missing or not a finite number");
}

bool boolean(const std::filesystem::path& file, const YAML::Node& node, const std::string& key) {
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(file, key, "'" + (node.IsScalar() ? node.Scalar() : std::string("<not a scalar>")) + "': must be true or false");
}

Sweep load_sweep(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw std::invalid_argument(file.string() + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file.string() + ": cannot read: " + e.what());
  }
  check_keys(file, root, "", {"scenario", "lateral_velocities_mps", "repetitions", "drift_centre_s", "setups"});
  Sweep s;
  if (!root["scenario"]) fail(file, "scenario", "missing");
  s.scenario = (file.parent_path() / root["scenario"].as<std::string>()).lexically_normal();
  const YAML::Node v = root["lateral_velocities_mps"];
  if (!v || !v.IsSequence() || v.size() == 0) fail(file, "lateral_velocities_mps", "must be a non-empty list, m/s");
  for (std::size_t i = 0; i < v.size(); ++i) {
    s.lateral_velocities_mps.push_back(number(file, v[i], "lateral_velocities_mps[" + std::to_string(i) + "]"));
  }
  if (root["repetitions"]) {
    const double r = number(file, root["repetitions"], "repetitions");
    if (!(r >= 1 && r <= 100 && r == std::floor(r))) fail(file, "repetitions", "must be a whole number in [1, 100]");
    s.repetitions = static_cast<int>(r);
  }
  if (root["drift_centre_s"]) s.drift_centre_s = number(file, root["drift_centre_s"], "drift_centre_s");
  const YAML::Node setups = root["setups"];
  if (!setups || !setups.IsMap() || setups.size() == 0) fail(file, "setups", "must map set-up names to settings");
  for (const auto& e : setups) {
    Setup setup;
    setup.name = e.first.as<std::string>();
    const std::string key = "setups." + setup.name;
    check_keys(file, e.second, key,
               {"preset", "rate_hz", "zero_order_hold", "prediction", "delay_compensation", "prediction_filter_s"});
    if (e.second["preset"]) setup.preset = e.second["preset"].as<std::string>();
    if (e.second["rate_hz"]) setup.rate_hz = number(file, e.second["rate_hz"], key + ".rate_hz");
    if (e.second["zero_order_hold"]) setup.zero_order_hold = boolean(file, e.second["zero_order_hold"], key + ".zero_order_hold");
    if (e.second["prediction"]) {
      const std::string model = e.second["prediction"].as<std::string>();
      if (model != "velocity" && model != "position-only") {
        fail(file, key + ".prediction", "'" + model + "': must be velocity or position-only");
      }
      setup.position_only = model == "position-only";
    }
    if (e.second["delay_compensation"]) setup.delay_compensation = boolean(file, e.second["delay_compensation"], key + ".delay_compensation");
    if (e.second["prediction_filter_s"]) {
      setup.prediction_filter_s = number(file, e.second["prediction_filter_s"], key + ".prediction_filter_s");
      if (setup.prediction_filter_s < 0.0) fail(file, key + ".prediction_filter_s", "must be >= 0 s");
    }
    s.setups.push_back(setup);
  }
  return s;
}

struct Cell {
  double mae_sum = 0.0, true_sum = 0.0;
  int runs = 0, docked = 0;
  std::map<std::string, int> reasons;  // why the others did not dock
};

void write_svg(const Sweep& sweep, const std::vector<std::vector<Cell>>& cells, std::ostream& out) {
  const double W = 760, H = 440, left = 70, right = 170, top = 40, bottom = 60;
  const double v_max = *std::max_element(sweep.lateral_velocities_mps.begin(), sweep.lateral_velocities_mps.end());
  const double v_min = *std::min_element(sweep.lateral_velocities_mps.begin(), sweep.lateral_velocities_mps.end());
  double e_max = 0.005;
  for (const auto& row : cells) {
    for (const auto& c : row) e_max = std::max(e_max, c.runs ? c.mae_sum / c.runs : 0.0);
  }
  const auto X = [&](double v) { return left + (W - left - right) * (v - v_min) / std::max(v_max - v_min, 1e-9); };
  const auto Y = [&](double e) { return top + (H - top - bottom) * (1.0 - e / e_max); };
  const char* colours[] = {"#dc2626", "#1d4ed8", "#16a34a", "#9333ea"};
  char buf[320];
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  std::snprintf(buf, sizeof buf,
                "<text x=\"%g\" y=\"22\" font-size=\"14\">MAE of the tracking error vs lateral velocity (filled: all runs docked)</text>\n"
                "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#444\"/>\n",
                left, left, top, W - left - right, H - top - bottom);
  out << buf;
  for (int g = 0; g <= 4; ++g) {
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%.1f\" text-anchor=\"end\">%.0f mm</text>\n", left - 6,
                  Y(e_max * g / 4.0) + 4, 1000.0 * e_max * g / 4.0);
    out << buf;
  }
  for (double v : sweep.lateral_velocities_mps) {
    std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%.2f</text>\n", X(v), H - bottom + 16, v);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">lateral velocity, m/s</text>\n",
                (left + W - right) / 2, H - 18);
  out << buf;
  for (std::size_t s = 0; s < sweep.setups.size(); ++s) {
    const char* colour = colours[s % 4];
    out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
    for (std::size_t k = 0; k < sweep.lateral_velocities_mps.size(); ++k) {
      const Cell& c = cells[s][k];
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(sweep.lateral_velocities_mps[k]), Y(c.runs ? c.mae_sum / c.runs : 0));
      out << buf;
    }
    out << "\"/>\n";
    for (std::size_t k = 0; k < sweep.lateral_velocities_mps.size(); ++k) {
      const Cell& c = cells[s][k];
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" stroke=\"%s\" fill=\"%s\"/>\n",
                    X(sweep.lateral_velocities_mps[k]), Y(c.runs ? c.mae_sum / c.runs : 0), colour,
                    c.docked == c.runs ? colour : "white");
      out << buf;
    }
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" fill=\"%s\">%s</text>\n", W - right + 12, top + 20.0 + 18.0 * static_cast<double>(s),
                  colour, sweep.setups[s].name.c_str());
    out << buf;
  }
  out << "</svg>\n";
}

struct SweepArgs {
  std::string sweep;
  std::string out = "dockplan-sweep";
  DdsFlags dds;
};

int sim_sweep(const SweepArgs& args) {
  const transport::ParticipantOptions dds = args.dds.options();
  const Sweep sweep = load_sweep(args.sweep);
  const hardware::Scenario scenario = hardware::LoadScenario(sweep.scenario);
  std::filesystem::create_directories(args.out);
  std::ofstream csv(std::filesystem::path(args.out) / "sweep.csv");
  csv << "setup,lateral_velocity_mps,repetition,docked,phase,tracking_mae_m,true_error_mae_m,time_to_capture_s,"
         "limit_violations,reason\n";
  std::vector<std::vector<Cell>> cells(sweep.setups.size(), std::vector<Cell>(sweep.lateral_velocities_mps.size()));
  for (std::size_t s = 0; s < sweep.setups.size(); ++s) {
    for (std::size_t k = 0; k < sweep.lateral_velocities_mps.size(); ++k) {
      for (int r = 0; r < sweep.repetitions; ++r) {
        SimOptions o;
        o.dds = dds;
        o.preset = sweep.setups[s].preset;
        o.control_rate_hz = sweep.setups[s].rate_hz;
        o.zero_order_hold = sweep.setups[s].zero_order_hold;
        o.position_only_prediction = sweep.setups[s].position_only;
        o.delay_compensation = sweep.setups[s].delay_compensation;
        o.prediction_filter_s = sweep.setups[s].prediction_filter_s;
        o.lateral_velocity_mps = sweep.lateral_velocities_mps[k];
        o.drift_centre_s = sweep.drift_centre_s;
        o.seed_offset = static_cast<std::uint64_t>(r);
        const SimSummary sum = RunLabSimulation(scenario, default_model(), default_study("hitl"), o);
        Cell& c = cells[s][k];
        ++c.runs;
        c.mae_sum += sum.tracking_mae_m;
        c.true_sum += sum.path_error_mae_m;
        if (sum.docked) {
          ++c.docked;
        } else {
          ++c.reasons[sum.phase + ": " + sum.reason.substr(0, sum.reason.find(':'))];
        }
        std::string reason = sum.reason;
        std::replace(reason.begin(), reason.end(), ',', ';');
        char line[512];
        std::snprintf(line, sizeof line, "%s,%.3f,%d,%s,%s,%.6f,%.6f,%.3f,%llu,%s\n", sweep.setups[s].name.c_str(),
                      sweep.lateral_velocities_mps[k], r, sum.docked ? "true" : "false", sum.phase.c_str(),
                      sum.tracking_mae_m, sum.path_error_mae_m, sum.docked ? sum.time_to_capture_s : -1.0,
                      static_cast<unsigned long long>(sum.limit_violations), reason.c_str());
        csv << line;
        std::fprintf(stderr, "dockplan sim-sweep: %s", line);
      }
    }
  }
  std::printf("lateral velocity m/s |");
  for (const auto& setup : sweep.setups) std::printf(" %-30s |", (setup.name + ": MAE mm (true) docked").c_str());
  std::printf("\n");
  for (std::size_t k = 0; k < sweep.lateral_velocities_mps.size(); ++k) {
    std::printf("%20.3f |", sweep.lateral_velocities_mps[k]);
    for (std::size_t s = 0; s < sweep.setups.size(); ++s) {
      const Cell& c = cells[s][k];
      std::printf(" %8.1f (%6.1f)   %3d/%-3d        |", 1000.0 * c.mae_sum / c.runs, 1000.0 * c.true_sum / c.runs, c.docked,
                  c.runs);
    }
    std::printf("\n");
  }
  std::printf("\nruns that did not dock:\n");
  for (std::size_t s = 0; s < sweep.setups.size(); ++s) {
    for (std::size_t k = 0; k < sweep.lateral_velocities_mps.size(); ++k) {
      for (const auto& [why, n] : cells[s][k].reasons) {
        std::printf("  %s at %.3f m/s: %d x %s\n", sweep.setups[s].name.c_str(), sweep.lateral_velocities_mps[k], n, why.c_str());
      }
    }
  }
  std::ofstream svg(std::filesystem::path(args.out) / "sweep.svg");
  write_svg(sweep, cells, svg);
  std::printf("wrote %s/{sweep.csv, sweep.svg}\n", args.out.c_str());
  return 0;
}

}  // namespace

Command add_sim_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sim-sweep", "Fig. 8: a lab scenario over lateral velocities for several controller set-ups");
  sub->add_option("sweep", args->sweep, "sweep YAML (models/sweeps/fig8.yaml)")->required();
  sub->add_option("--out", args->out, "output folder: sweep.csv, sweep.svg")->capture_default_str();
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return sim_sweep(*args); }};
}

}  // namespace dockplan::apps
