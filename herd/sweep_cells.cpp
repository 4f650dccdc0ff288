// The cells of a sweep's grid: their names, their fault plans, their scenario text, and whether
// each needs processes or runs inside herd.
#include "sweep.hpp"

#include "herd/scenario.hpp"
#include "herd/yaml_field.hpp"

#include <cctype>
#include <cstdio>
#include <functional>
#include <sstream>

namespace herd::cli {

namespace {

using yaml_field::fmt;

/// Run directories take the value as it reads, without characters a shell or a path would mind.
std::string name_part(const std::string& v) {
  std::string out;
  for (char c : v) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  return out;
}

/// `<scenario>-loss<L>-<qos>`, then every other axis the spec gives more than one value, then `-s<seed>`.
std::string cell_name(const SweepSpec& spec, const SweepCell& c) {
  std::string n = spec.scenario_names[c.scenario] + "-loss" + fmt(c.loss) + "-" + c.qos;
  const auto part = [&n](bool swept, const std::string& text) {
    if (swept) n += "-" + name_part(text);
  };
  part(spec.loss_model.size() > 1, c.loss_model);
  part(spec.delay_ms.size() > 1, "d" + fmt(c.delay_ms));
  part(spec.jitter_ms.size() > 1, "j" + fmt(c.jitter_ms));
  part(spec.clock.size() > 1, c.clock);
  part(spec.mode.size() > 1, c.mode);
  part(spec.strategy.size() > 1, c.strategy);
  part(spec.max_time.size() > 1, "T" + (c.max_time ? fmt(*c.max_time) : std::string()));
  for (std::size_t k = 0; k < spec.overrides.size(); ++k)
    part(spec.overrides[k].values.size() > 1, spec.overrides[k].key + c.overrides[k]);
  return n + "-s" + std::to_string(c.seed);
}

/// Calls `each` with every combination of the overrides' values (one, empty, when there is none).
void override_grid(const SweepSpec& spec, std::vector<std::string>& at, std::size_t k,
                   const std::function<void(const std::vector<std::string>&)>& each) {
  if (k == spec.overrides.size()) return each(at);
  for (const std::string& v : spec.overrides[k].values) {
    at.push_back(v);
    override_grid(spec, at, k + 1, each);
    at.pop_back();
  }
}

template <typename T>
std::vector<T> or_one(const std::vector<T>& v, T fallback) {
  return v.empty() ? std::vector<T>{fallback} : v;
}

}  // namespace

std::vector<SweepCell> sweep_cells(const SweepSpec& spec) {
  std::vector<SweepCell> cells;
  std::vector<std::string> at;
  const std::vector<double> max_times = or_one(spec.max_time, -1.0);  // -1: the scenario's
  for (std::size_t si = 0; si < spec.scenarios.size(); ++si)
    for (double loss : spec.loss)
      for (const std::string& model : spec.loss_model)
        for (double delay : spec.delay_ms)
          for (double jitter : spec.jitter_ms)
            for (const std::string& clock : or_one(spec.clock, std::string()))
              for (const std::string& qos : spec.qos)
                for (const std::string& mode : or_one(spec.mode, std::string()))
                  for (const std::string& strategy : or_one(spec.strategy, std::string()))
                    for (double max_time : max_times)
                      override_grid(spec, at, 0, [&](const std::vector<std::string>& values) {
                        for (std::uint64_t seed : spec.seeds) {
                          SweepCell c{cells.size(), si, loss, model, delay, jitter, clock, qos, mode, strategy,
                                      max_time > 0 ? std::optional<double>(max_time) : std::nullopt,
                                      values, seed, ""};
                          c.name = cell_name(spec, c);
                          cells.push_back(std::move(c));
                        }
                      });
  return cells;
}

bool sweep_cell_fault_free(const SweepCell& c) { return c.loss == 0.0 && c.delay_ms == 0.0 && c.jitter_ms == 0.0; }

bool sweep_cell_in_process(const SweepSpec& spec, const SweepCell& c) {
  const std::string mode = c.mode.empty() ? spec.scenario_modes[c.scenario] : c.mode;
  // A link in simulated time acts inside herd as it does in the world (its delivery ticks come
  // from the plan's seed), so such a cell needs no process either.
  return spec.processes == "auto" && mode == "lockstep" && (sweep_cell_fault_free(c) || c.clock == "simulated");
}

std::string sweep_fault_yaml(const SweepSpec& spec, const SweepCell& c) {
  std::ostringstream y;
  y << "# written by herd sweep " << spec.name << ": " << c.loss_model << " loss " << fmt(c.loss) << ", delay "
    << fmt(c.delay_ms) << " ms +- " << fmt(c.jitter_ms) << " ms on " << spec.link_from << " -> " << spec.link_to << "\n";
  y << "faults:\n  seed: " << c.seed << "\n";
  if (sweep_cell_fault_free(c)) {
    y << "  links: []\n";
    return y.str();
  }
  y << "  links:\n    - {from: " << spec.link_from << ", to: " << spec.link_to;
  if (c.loss > 0.0 && c.loss_model == "gilbert_elliott") {
    // A bad state that loses every message, left with r = 1 / burst_length: the mean loss is p / (p + r).
    const double r = 1.0 / spec.burst_length;
    y << ", loss: {model: gilbert_elliott, p: " << fmt(r * c.loss / (1.0 - c.loss), 12) << ", r: " << fmt(r, 12)
      << ", loss_in_bad: 1, loss_in_good: 0}";
  } else if (c.loss > 0.0) {
    y << ", loss: " << fmt(c.loss);
  }
  if (c.delay_ms > 0.0) y << ", delay_ms: " << fmt(c.delay_ms);
  if (c.jitter_ms > 0.0) y << ", jitter_ms: " << fmt(c.jitter_ms);
  if (!c.clock.empty()) y << ", clock: " << c.clock;
  y << "}\n";
  return y.str();
}

std::optional<std::string> sweep_cell_scenario(const SweepSpec& spec, const SweepCell& c) {
  std::vector<std::pair<std::string, std::string>> values;
  if (c.max_time) values.emplace_back("simulation.max_time", fmt(*c.max_time, 12));
  for (std::size_t k = 0; k < spec.overrides.size(); ++k) values.emplace_back(spec.overrides[k].key, c.overrides[k]);
  if (values.empty()) return std::nullopt;
  const std::string& path = spec.scenarios[c.scenario];
  return with_scenario_values(read_text_file(path), path, values);
}

std::vector<std::string> sweep_axis_columns(const SweepSpec& spec) {
  std::vector<std::string> cols{"delay_ms", "jitter_ms", "loss_model", "clock", "mode", "strategy", "max_time"};
  for (const SweepOverride& o : spec.overrides) cols.push_back(o.key);
  return cols;
}

std::vector<std::string> sweep_axis_values(const SweepSpec& spec, const SweepCell& c) {
  std::vector<std::string> v{fmt(c.delay_ms),
                             fmt(c.jitter_ms),
                             c.loss_model,
                             c.clock.empty() ? "wall" : c.clock,
                             c.mode.empty() ? spec.scenario_modes[c.scenario] : c.mode,
                             c.strategy.empty() ? spec.scenario_strategies[c.scenario] : c.strategy,
                             fmt(c.max_time ? *c.max_time : spec.scenario_max_times[c.scenario], 10)};
  for (const std::string& o : c.overrides) v.push_back(o);
  return v;
}

}  // namespace herd::cli
