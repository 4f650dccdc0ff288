// The formation graph of MODEL.md section 2: validation (minimal persistence), structure, roles, R_F.
#pragma once

#include "herd/geometry.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace herd {

/// i -> j: agent `from` keeps its distance `d` to agent `to`.
struct Edge {
  int from = 0;
  int to = 0;
  double d = 0.0;  ///< desired distance d_ij, metres
};

enum class Structure { LeaderFollower, ThreeColeader };

/// Role of a sheep, read from its out-degree (DOF = 2 - out-degree).
enum class Role {
  Leader,         ///< leader-follower: out-degree 0 (2 DOF)
  FirstFollower,  ///< leader-follower: out-degree 1, its edge points to the leader (1 DOF)
  Coleader,       ///< 3-coleader: out-degree 1, edges form a 3-cycle (1 DOF)
  Follower,       ///< ordinary follower: out-degree 2 (0 DOF)
};

/// Which rule of MODEL.md section 2 a formation breaks.
enum class FormationRule {
  TooFewAgents,  ///< N < 3
  BadEdge,       ///< self loop, duplicate edge (in either direction), or unknown id
  EdgeCount,     ///< |E| != 2N - 3
  Laman,         ///< some subset of k vertices spans more than 2k - 3 edges
  OutDegree,     ///< some out-degree > 2
  Structure,     ///< neither leader-follower nor 3-coleader
  Degenerate,    ///< initial positions not infinitesimally rigid (rank of rigidity matrix < 2N - 3)
};

const char* to_string(FormationRule rule);
const char* to_string(Structure s);
const char* to_string(Role r);

class FormationError : public std::runtime_error {
 public:
  FormationError(FormationRule rule, const std::string& message)
      : std::runtime_error(message), rule_(rule) {}
  FormationRule rule() const { return rule_; }

 private:
  FormationRule rule_;
};

/// A validated, minimally persistent formation.
struct Formation {
  std::vector<int> ids;          ///< sheep ids, ascending
  std::vector<Vec2> shape;       ///< desired (initial) positions, same order as ids, metres
  std::vector<Edge> edges;       ///< in the order given; d from the initial positions
  Structure structure = Structure::ThreeColeader;
  std::vector<Role> roles;       ///< same order as ids
  double R_F = 0.0;              ///< radius of the smallest circle enclosing `shape`, metres
  std::vector<std::string> warnings;  ///< e.g. a near-collinear follower triangle

  /// Index of `id` in `ids`, or -1.
  int index_of(int id) const;
  Role role_of(int id) const;
  /// Out-edges of `id`, in the order they were given.
  std::vector<Edge> out_edges(int id) const;
  /// Whether this sheep may observe the sheepdog (leader or coleader).
  bool senses_sheepdog(int id) const;
};

/// Validates and builds a formation. Throws FormationError naming the rule that failed.
/// `positions[k]` belongs to `ids[k]`; ids need not be sorted but must be unique.
Formation make_formation(const std::vector<int>& ids, const std::vector<Vec2>& positions,
                         const std::vector<std::pair<int, int>>& edges);

/// Pebble game (2, 3): true when the undirected graph on n vertices is minimally rigid
/// (exactly 2n - 3 edges and every subset of k >= 2 vertices spans at most 2k - 3).
/// Vertices are 0..n-1.
bool is_laman(int n, const std::vector<std::pair<int, int>>& edges);

/// Rank of the rigidity matrix of the framework (positions, undirected edges).
int rigidity_rank(const std::vector<Vec2>& positions, const std::vector<std::pair<int, int>>& edges);

}  // namespace herd
