// `herd generate`: a scenario YAML that `herd check` accepts, for N sheep on a layout, from a seed.
#pragma once

#include "herd/formation.hpp"
#include "herd/formation_builder.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace herd {

constexpr int kMaxGeneratedSheep = 400;      ///< beyond this, validation (an SVD of 2N x 2N) takes seconds
constexpr int kMaxGeneratedObstacles = 20;
constexpr double kMaxGeneratedArenaM2 = 2.0e5;  ///< 20 million 0.1 m cells: A* and the map stay well under a second

/// Baffles across the arena with the formation in the open, or random rectangles of several shapes.
enum class MapKind { Baffles, Cluttered };
/// Where c_F(0) is put on a cluttered map: in the open (anywhere), against a wall, in a corner.
enum class StartPlace { Open, Wall, Corner, Anywhere };

const char* to_string(MapKind m);
const char* to_string(StartPlace s);

struct GenerateOptions {
  int sheep = 0;                                   ///< N, 3..kMaxGeneratedSheep
  Structure structure = Structure::ThreeColeader;  ///< coleader or leader-follower
  Layout layout = Layout::Grid;
  int obstacles = 0;                               ///< K, 0..kMaxGeneratedObstacles
  std::uint64_t seed = 1;                          ///< draws the random layout and the obstacles
  MapKind map = MapKind::Baffles;                  ///< --map
  StartPlace start = StartPlace::Open;             ///< --start (cluttered maps only)
};

/// A refused option. what() = "OPTION: problem", e.g. "--sheep: must be 3..400, got 2".
class GenerateError : public std::runtime_error {
 public:
  GenerateError(std::string option, const std::string& problem)
      : std::runtime_error(option + ": " + problem), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

/// "coleader" or "leader-follower"; anything else throws GenerateError("--structure", ...).
Structure parse_structure(const std::string& name);
/// "grid", "ring" or "random"; anything else throws GenerateError("--layout", ...).
Layout parse_layout(const std::string& name);

/// "baffles" or "cluttered"; anything else throws GenerateError("--map", ...).
MapKind parse_map(const std::string& name);
/// "open", "wall", "corner" or "anywhere"; anything else throws GenerateError("--start", ...).
StartPlace parse_start(const std::string& name);

/// A whole number 0..2^64-1 in decimal; anything else throws GenerateError("--seed", ...).
std::uint64_t parse_seed(const std::string& text);

/// The command line that regenerates these options, every option spelled out.
std::string generate_command(const GenerateOptions& options);

/// The scenario file's text: the same options give the same bytes. Throws GenerateError for an
/// option out of range or obstacles that need an arena larger than kMaxGeneratedArenaM2.
std::string generate_scenario(const GenerateOptions& options);

}  // namespace herd
