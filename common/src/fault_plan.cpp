// Fault plans: strict parsing of the `faults:` section (names the file and field of every mistake),
// the plan's queries, and YAML output that the parser reads back.
#include "herd/fault_plan.hpp"

#include "herd/agent_name.hpp"
#include "herd/file_keys.hpp"
#include "herd/scenario.hpp"
#include "herd/yaml_field.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace herd {

namespace {

using namespace yaml_field;

constexpr const char* kAny = "any";
constexpr const char* kWorld = "world";

std::string known_list(const std::vector<std::string>& names, bool with_any) {
  std::string all = with_any ? kAny : "";
  for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

// A process name from `processes`, or "any" when `any_ok`.
std::string read_process(const Field& f, const std::vector<std::string>& processes, bool any_ok) {
  const std::string name = f.text();
  if (name == kAny) {
    f.check(any_ok, "'any' is allowed in links only; name one process");
    return name;
  }
  if (std::find(processes.begin(), processes.end(), name) != processes.end()) return name;
  // Suggest a name only when one alone is the closest: "sheep-9" is as near every sheep-N.
  std::vector<std::string> candidates = processes;
  if (any_ok) candidates.insert(candidates.begin(), kAny);
  std::string best = closest(name, candidates);
  if (!best.empty()) {
    const std::size_t d = edit_distance(name, best);
    if (std::count_if(candidates.begin(), candidates.end(), [&](const std::string& c) { return edit_distance(name, c) == d; }) > 1)
      best.clear();
  }
  f.fail("unknown process '" + name + "'" + (best.empty() ? "" : ", did you mean '" + best + "'?") +
         " (known: " + known_list(processes, any_ok) + ")");
}

LossSpec read_loss(const Field& f) {
  LossSpec loss;
  if (f.is_scalar()) {
    loss.model = LossSpec::Model::Bernoulli;
    loss.p_loss = f.probability();
    return loss;
  }
  f.check(f.is_map(), "expected a probability or a map {model: bernoulli | gilbert_elliott, ...}, got " + f.describe());
  // Without a model, a misspelt key (say "modle") is the likelier mistake than a forgotten one.
  if (!f.optional("model")) {
    std::vector<const char*> any_model = file_keys("loss.bernoulli");
    for (const char* k : file_keys("loss.gilbert_elliott"))
      if (std::find(any_model.begin(), any_model.end(), std::string(k)) == any_model.end()) any_model.push_back(k);
    f.check_keys(any_model);
  }
  const Field model_f = f.require("model");
  const std::string model = model_f.text();
  if (model == "bernoulli") {
    f.check_keys(file_keys("loss.bernoulli"));
    loss.model = LossSpec::Model::Bernoulli;
    loss.p_loss = f.require("p_loss").probability();
  } else if (model == "gilbert_elliott") {
    f.check_keys(file_keys("loss.gilbert_elliott"));
    loss.model = LossSpec::Model::GilbertElliott;
    loss.p = f.require("p").probability();
    loss.r = f.require("r").probability();
    if (auto v = f.optional("loss_in_bad")) loss.loss_in_bad = v->probability();
    if (auto v = f.optional("loss_in_good")) loss.loss_in_good = v->probability();
  } else {
    const std::string best = closest(model, std::vector<std::string>{"bernoulli", "gilbert_elliott"});
    model_f.fail("unknown model '" + model + "'" + (best.empty() ? "" : ", did you mean '" + best + "'?") +
                 " (expected bernoulli or gilbert_elliott)");
  }
  return loss;
}

LinkFault read_link(const Field& f, const std::vector<std::string>& processes) {
  f.check_keys(file_keys("faults.links[]"));
  LinkFault link;
  if (auto v = f.optional("from")) link.from = read_process(*v, processes, true);
  if (auto v = f.optional("to")) link.to = read_process(*v, processes, true);
  if (auto v = f.optional("loss")) link.loss = read_loss(*v);
  if (auto v = f.optional("delay_ms")) link.delay_ms = v->non_negative();
  if (auto v = f.optional("jitter_ms")) {
    link.jitter_ms = v->non_negative();
    v->check(link.jitter_ms <= link.delay_ms, "must be <= delay_ms (" + fmt(link.delay_ms) +
                                                  ": a message cannot arrive before it was sent), got " +
                                                  fmt(link.jitter_ms));
  }
  if (auto v = f.optional("clock")) {
    const std::string clock = v->text();
    v->check(clock == "wall" || clock == "simulated", "expected wall or simulated, got '" + clock + "'");
    link.clock = clock == "simulated" ? LinkClock::Simulated : LinkClock::Wall;
  }
  return link;
}

CrashFault read_crash(const Field& f, const std::vector<std::string>& processes) {
  f.check_keys(file_keys("faults.crashes[]"));
  CrashFault crash;
  const Field process = f.require("process");
  crash.process = read_process(process, processes, false);
  crash.at = f.require("at").non_negative();
  if (auto v = f.optional("restart_after")) crash.restart_after = v->positive();
  // A run cannot go on without its world; it goes on from the world's last checkpoint.
  if (crash.process == kWorld && !crash.restart_after)
    throw ScenarioError(f.file(), f.path() + ".restart_after", "required for the world: the run cannot go on without it (herd run restarts it "
                                  "from its last checkpoint)");
  return crash;
}

PartitionFault read_partition(const Field& f, const std::vector<std::string>& processes) {
  f.check_keys(file_keys("faults.partitions[]"));
  PartitionFault part;
  const Field list = f.require("processes");
  const std::vector<Field> names = list.items();
  list.check(!names.empty(), "must name at least one process");
  for (const Field& n : names) {
    const std::string name = read_process(n, processes, false);
    n.check(std::find(part.processes.begin(), part.processes.end(), name) == part.processes.end(),
            "'" + name + "' is named twice");
    part.processes.push_back(name);
  }
  part.from = f.require("from").non_negative();
  const Field to = f.require("to");
  part.to = to.number();
  to.check(part.to > part.from, "must be > from (" + fmt(part.from) + "), got " + fmt(part.to));
  return part;
}

// Shortest decimal text that reads back as exactly x.
std::string exact(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

// A name as a YAML scalar: plain when that reads back as the same string, else double-quoted.
std::string scalar(const std::string& s) {
  const bool plain =
      !s.empty() && std::isalpha(static_cast<unsigned char>(s[0])) &&
      std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; }) &&
      s != "null" && s != "Null" && s != "NULL";
  if (plain) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += esc;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

namespace yaml_field {

FaultPlan read_faults(const Field& f, const std::vector<std::string>& processes) {
  f.check_keys(file_keys("faults"));
  FaultPlan plan;
  if (auto v = f.optional("seed")) plan.seed = v->unsigned64();
  if (auto v = f.optional("links"))
    for (const Field& item : v->items()) plan.links.push_back(read_link(item, processes));
  if (auto v = f.optional("crashes"))
    for (const Field& item : v->items()) plan.crashes.push_back(read_crash(item, processes));
  if (auto v = f.optional("partitions"))
    for (const Field& item : v->items()) plan.partitions.push_back(read_partition(item, processes));
  return plan;
}

}  // namespace yaml_field

double LossSpec::mean_loss() const {
  switch (model) {
    case Model::None: return 0.0;
    case Model::Bernoulli: return p_loss;
    case Model::GilbertElliott: {
      // Stationary probability of the bad state; with p + r = 0 the chain never leaves its
      // initial (good) state.
      const double pi_bad = (p + r > 0.0) ? p / (p + r) : 0.0;
      return pi_bad * loss_in_bad + (1.0 - pi_bad) * loss_in_good;
    }
  }
  return 0.0;
}

bool LinkFault::matches(const std::string& sender, const std::string& receiver) const {
  return (from == kAny || from == sender) && (to == kAny || to == receiver);
}

const LinkFault* FaultPlan::link(const std::string& sender, const std::string& receiver) const {
  for (const LinkFault& l : links)
    if (l.matches(sender, receiver)) return &l;
  return nullptr;
}

bool FaultPlan::partitioned(const std::string& process, double t) const {
  for (const PartitionFault& p : partitions)
    if (t >= p.from && t < p.to && std::find(p.processes.begin(), p.processes.end(), process) != p.processes.end())
      return true;
  return false;
}

std::vector<std::string> process_names(int sheep_count) {
  std::vector<std::string> names{kWorld, "sheepdog"};
  for (int k = 1; k <= sheep_count; ++k) names.push_back(agent_name(k));
  return names;
}

FaultPlan parse_fault_file(const std::string& yaml_text, const std::string& source,
                           const std::vector<std::string>& processes) {
  const YAML::Node top = load_document(yaml_text, source);
  const Field root(top, "", source);
  if (!top.IsMap()) throw ScenarioError(source, "(top level)", "expected a map with the one key 'faults', got " + root.describe());
  root.check_keys(file_keys("fault_file"));
  return yaml_field::read_faults(root.require("faults"), processes);
}

std::string to_yaml(const FaultPlan& plan) {
  std::ostringstream out;
  out << "faults:\n";
  out << "  seed: " << plan.seed << "\n";
  if (!plan.links.empty()) {
    out << "  links:\n";
    for (const LinkFault& l : plan.links) {
      out << "    - {from: " << scalar(l.from) << ", to: " << scalar(l.to);
      switch (l.loss.model) {
        case LossSpec::Model::None: break;
        case LossSpec::Model::Bernoulli: out << ", loss: " << exact(l.loss.p_loss); break;
        case LossSpec::Model::GilbertElliott:
          out << ", loss: {model: gilbert_elliott, p: " << exact(l.loss.p) << ", r: " << exact(l.loss.r)
              << ", loss_in_bad: " << exact(l.loss.loss_in_bad) << ", loss_in_good: " << exact(l.loss.loss_in_good) << "}";
          break;
      }
      if (l.delay_ms != 0.0 || l.jitter_ms != 0.0) out << ", delay_ms: " << exact(l.delay_ms);
      if (l.jitter_ms != 0.0) out << ", jitter_ms: " << exact(l.jitter_ms);
      if (l.clock == LinkClock::Simulated) out << ", clock: simulated";
      out << "}\n";
    }
  }
  if (!plan.crashes.empty()) {
    out << "  crashes:\n";
    for (const CrashFault& c : plan.crashes) {
      out << "    - {process: " << scalar(c.process) << ", at: " << exact(c.at);
      if (c.restart_after) out << ", restart_after: " << exact(*c.restart_after);
      out << "}\n";
    }
  }
  if (!plan.partitions.empty()) {
    out << "  partitions:\n";
    for (const PartitionFault& p : plan.partitions) {
      out << "    - {processes: [";
      for (std::size_t k = 0; k < p.processes.size(); ++k) out << (k ? ", " : "") << scalar(p.processes[k]);
      out << "], from: " << exact(p.from) << ", to: " << exact(p.to) << "}\n";
    }
  }
  return out.str();
}

}  // namespace herd
