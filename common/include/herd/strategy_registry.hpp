// Sheepdog strategies and sheep laws by name: what `sheepdog.strategy` and `formation.law` select.
#pragma once

#include "herd/grid_map.hpp"
#include "herd/sheep_law.hpp"
#include "herd/sheepdog_strategy.hpp"

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace herd {

/// The default of both registries: the paper's laws.
constexpr const char* kPaperStrategy = "paper";

/// `map` outlives the strategy it is given to.
using SheepdogStrategyFactory =
    std::function<std::unique_ptr<SheepdogStrategy>(const SheepdogConfig&, const GridMap&)>;
using SheepLawFactory = std::function<std::unique_ptr<SheepLaw>(
    const Formation& formation, int id, const ControlParams& params, double v_max)>;

/// A name the registry does not know; what() lists the known ones.
class UnknownStrategy : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Known sheepdog strategies, in registration order (built-ins first: paper, routed).
std::vector<std::string> sheepdog_strategy_names();
/// Throws UnknownStrategy for a name not registered.
std::unique_ptr<SheepdogStrategy> make_sheepdog_strategy(const std::string& name, const SheepdogConfig& config,
                                                         const GridMap& map);
/// Adds (or replaces) a strategy, e.g. one written against the SDK and compiled into herd.
void register_sheepdog_strategy(const std::string& name, SheepdogStrategyFactory factory);

/// Known sheep laws (built-in: paper).
std::vector<std::string> sheep_law_names();
/// Throws UnknownStrategy for a name not registered.
std::unique_ptr<SheepLaw> make_sheep_law(const std::string& name, const Formation& formation, int id,
                                         const ControlParams& params, double v_max);
void register_sheep_law(const std::string& name, SheepLawFactory factory);

/// "paper, routed": the names joined for messages.
std::string join_names(const std::vector<std::string>& names);

}  // namespace herd
