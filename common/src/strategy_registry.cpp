// Sheepdog strategies and sheep laws by name: what `sheepdog.strategy` and `formation.law` select.
#include "herd/strategy_registry.hpp"

#include "herd/routed_strategy.hpp"
#include "herd/sheep_controller.hpp"
#include "herd/sheepdog_controller.hpp"

#include <mutex>
#include <utility>

namespace herd {
namespace {

template <typename Factory>
struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, Factory>> entries;  // registration order, for messages

  void put(const std::string& name, Factory f) {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& e : entries)
      if (e.first == name) {
        e.second = std::move(f);
        return;
      }
    entries.emplace_back(name, std::move(f));
  }
  std::vector<std::string> names() {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<std::string> out;
    for (const auto& e : entries) out.push_back(e.first);
    return out;
  }
  Factory find(const std::string& name, const char* what) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& e : entries)
        if (e.first == name) return e.second;
    }
    throw UnknownStrategy(std::string("unknown ") + what + " '" + name + "' (known: " + join_names(names()) + ")");
  }
};

Registry<SheepdogStrategyFactory>& dogs() {
  static Registry<SheepdogStrategyFactory>* r = [] {
    auto* reg = new Registry<SheepdogStrategyFactory>;
    reg->put(kPaperStrategy, [](const SheepdogConfig& c, const GridMap& m) -> std::unique_ptr<SheepdogStrategy> {
      return std::make_unique<SheepdogController>(c, m);
    });
    reg->put(kRoutedStrategy, [](const SheepdogConfig& c, const GridMap& m) -> std::unique_ptr<SheepdogStrategy> {
      return std::make_unique<RoutedStrategy>(c, m);
    });
    return reg;
  }();
  return *r;
}

Registry<SheepLawFactory>& laws() {
  static Registry<SheepLawFactory>* r = [] {
    auto* reg = new Registry<SheepLawFactory>;
    reg->put(kPaperStrategy, [](const Formation& f, int id, const ControlParams& p, double v) -> std::unique_ptr<SheepLaw> {
      return std::make_unique<SheepController>(f, id, p, v);
    });
    return reg;
  }();
  return *r;
}

}  // namespace

std::vector<std::string> sheepdog_strategy_names() { return dogs().names(); }

std::unique_ptr<SheepdogStrategy> make_sheepdog_strategy(const std::string& name, const SheepdogConfig& config,
                                                         const GridMap& map) {
  return dogs().find(name, "sheepdog strategy")(config, map);
}

void register_sheepdog_strategy(const std::string& name, SheepdogStrategyFactory factory) {
  dogs().put(name, std::move(factory));
}

std::vector<std::string> sheep_law_names() { return laws().names(); }

std::unique_ptr<SheepLaw> make_sheep_law(const std::string& name, const Formation& formation, int id,
                                         const ControlParams& params, double v_max) {
  return laws().find(name, "sheep law")(formation, id, params, v_max);
}

void register_sheep_law(const std::string& name, SheepLawFactory factory) { laws().put(name, std::move(factory)); }

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace herd
