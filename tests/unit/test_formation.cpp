// Unit tests for herd/formation.hpp: the rules of MODEL.md section 2, one failing case per rule.
#include "herd/formation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace herd {
namespace {

using ::testing::HasSubstr;
using IdEdges = std::vector<std::pair<int, int>>;

const std::vector<int> kIds{1, 2, 3, 4};

// The open_field scenario: a unit square, 1 top-left, 2 top-right, 3 bottom-right, 4 bottom-left.
const std::vector<Vec2> kSquare{Vec2(1.5, 2.5), Vec2(2.5, 2.5), Vec2(2.5, 1.5), Vec2(1.5, 1.5)};
const IdEdges kOpenFieldEdges{{1, 2}, {2, 3}, {3, 1}, {4, 1}, {4, 3}};

// Leader 1, first follower 2 -> 1, followers 3 and 4.
const std::vector<Vec2> kLeaderShape{Vec2(0, 0), Vec2(1, 0), Vec2(0.5, 1), Vec2(1.5, 1)};
const IdEdges kLeaderEdges{{2, 1}, {3, 1}, {3, 2}, {4, 2}, {4, 3}};

/// Runs make_formation expecting a FormationError; returns it for the caller to inspect.
FormationError expect_refused(const std::vector<int>& ids, const std::vector<Vec2>& pos,
                              const IdEdges& edges) {
  try {
    make_formation(ids, pos, edges);
  } catch (const FormationError& e) {
    return e;
  }
  ADD_FAILURE() << "make_formation accepted a formation that should be refused";
  return FormationError(FormationRule::TooFewAgents, "<accepted>");
}

// --- to_string ------------------------------------------------------------

TEST(Formation, NamesAreShortWords) {
  EXPECT_STREQ(to_string(Structure::LeaderFollower), "leader-follower");
  EXPECT_STREQ(to_string(Structure::ThreeColeader), "3-coleader");
  EXPECT_STREQ(to_string(Role::Leader), "leader");
  EXPECT_STREQ(to_string(Role::FirstFollower), "first follower");
  EXPECT_STREQ(to_string(Role::Coleader), "coleader");
  EXPECT_STREQ(to_string(Role::Follower), "follower");
  EXPECT_STREQ(to_string(FormationRule::TooFewAgents), "too few agents");
  EXPECT_STREQ(to_string(FormationRule::BadEdge), "bad edge");
  EXPECT_STREQ(to_string(FormationRule::EdgeCount), "edge count");
  EXPECT_STREQ(to_string(FormationRule::Laman), "Laman");
  EXPECT_STREQ(to_string(FormationRule::OutDegree), "out-degree");
  EXPECT_STREQ(to_string(FormationRule::Structure), "structure");
  EXPECT_STREQ(to_string(FormationRule::Degenerate), "degenerate geometry");
}

// --- valid formations -------------------------------------------------------

TEST(Formation, OpenFieldIsThreeColeader) {
  const Formation f = make_formation(kIds, kSquare, kOpenFieldEdges);
  EXPECT_EQ(f.structure, Structure::ThreeColeader);
  EXPECT_EQ(f.ids, kIds);
  EXPECT_EQ(f.role_of(1), Role::Coleader);
  EXPECT_EQ(f.role_of(2), Role::Coleader);
  EXPECT_EQ(f.role_of(3), Role::Coleader);
  EXPECT_EQ(f.role_of(4), Role::Follower);
  EXPECT_TRUE(f.warnings.empty());
}

TEST(Formation, OpenFieldRadiusIsHalfTheDiagonal) {
  const Formation f = make_formation(kIds, kSquare, kOpenFieldEdges);
  EXPECT_NEAR(f.R_F, std::sqrt(2.0) / 2.0, 1e-9);
}

TEST(Formation, OpenFieldDistancesComeFromInitialPositions) {
  const Formation f = make_formation(kIds, kSquare, kOpenFieldEdges);
  ASSERT_EQ(f.edges.size(), 5u);
  // Sides of the unit square are 1; 3 -> 1 is the diagonal.
  const double expected[] = {1.0, 1.0, std::sqrt(2.0), 1.0, 1.0};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(f.edges[k].from, kOpenFieldEdges[k].first) << "edge " << k;
    EXPECT_EQ(f.edges[k].to, kOpenFieldEdges[k].second) << "edge " << k;
    EXPECT_NEAR(f.edges[k].d, expected[k], 1e-12) << "edge " << k;
  }
}

TEST(Formation, OpenFieldLookups) {
  const Formation f = make_formation(kIds, kSquare, kOpenFieldEdges);
  EXPECT_EQ(f.index_of(1), 0);
  EXPECT_EQ(f.index_of(4), 3);
  EXPECT_EQ(f.index_of(9), -1);
  EXPECT_THROW(f.role_of(9), std::out_of_range);

  const std::vector<Edge> out4 = f.out_edges(4);
  ASSERT_EQ(out4.size(), 2u);
  EXPECT_EQ(out4[0].to, 1);  // in the order given
  EXPECT_EQ(out4[1].to, 3);
  ASSERT_EQ(f.out_edges(2).size(), 1u);
  EXPECT_EQ(f.out_edges(2)[0].to, 3);

  EXPECT_TRUE(f.senses_sheepdog(1));
  EXPECT_TRUE(f.senses_sheepdog(2));
  EXPECT_TRUE(f.senses_sheepdog(3));
  EXPECT_FALSE(f.senses_sheepdog(4));
}

TEST(Formation, SortsIdsAndKeepsShapeAndEdgesAligned) {
  // The same square given in the order 3, 1, 4, 2.
  const Formation f = make_formation({3, 1, 4, 2}, {kSquare[2], kSquare[0], kSquare[3], kSquare[1]},
                                     kOpenFieldEdges);
  EXPECT_EQ(f.ids, kIds);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(f.shape[k], kSquare[k]) << "sheep " << f.ids[k];
  }
  EXPECT_EQ(f.roles[3], Role::Follower);
  EXPECT_EQ(f.edges[0].from, 1);
  EXPECT_NEAR(f.edges[2].d, std::sqrt(2.0), 1e-12);
}

TEST(Formation, LeaderFollowerRoles) {
  const Formation f = make_formation(kIds, kLeaderShape, kLeaderEdges);
  EXPECT_EQ(f.structure, Structure::LeaderFollower);
  EXPECT_EQ(f.role_of(1), Role::Leader);
  EXPECT_EQ(f.role_of(2), Role::FirstFollower);
  EXPECT_EQ(f.role_of(3), Role::Follower);
  EXPECT_EQ(f.role_of(4), Role::Follower);
  EXPECT_TRUE(f.senses_sheepdog(1));
  EXPECT_FALSE(f.senses_sheepdog(2));
  EXPECT_FALSE(f.senses_sheepdog(3));
  EXPECT_TRUE(f.out_edges(1).empty());
  // The parallelogram's long diagonal (0,0)-(1.5,1) is the diameter: the other two corners
  // are sqrt(0.25^2 + 0.5^2) = 0.56 from its midpoint, inside radius sqrt(3.25)/2 = 0.90.
  EXPECT_NEAR(f.R_F, std::sqrt(3.25) / 2.0, 1e-9);
}

TEST(Formation, WarnsAboutNearCollinearFollower) {
  // Follower 4 sits 0.05 below the midpoint of its targets 1 and 3:
  // sine of its angle = |(-1, 0.05) x (1, 0.05)| / 1.0025 = 0.1 / 1.0025 < 0.2.
  const std::vector<Vec2> pos{Vec2(0, 0), Vec2(1, 1), Vec2(2, 0), Vec2(1, -0.05)};
  const Formation f = make_formation(kIds, pos, kOpenFieldEdges);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_THAT(f.warnings[0], HasSubstr("sheep 4"));
}

TEST(Formation, NoWarningAtAModerateAngle) {
  // 0.25 below: sine = |(-1,0.25) x (1,0.25)| / 1.0625 = 0.5 / 1.0625 = 0.47.
  const std::vector<Vec2> pos{Vec2(0, 0), Vec2(1, 1), Vec2(2, 0), Vec2(1, -0.25)};
  EXPECT_TRUE(make_formation(kIds, pos, kOpenFieldEdges).warnings.empty());
}

// --- one refusal per rule ---------------------------------------------------------

TEST(Formation, RejectsTwoSheep) {
  const FormationError e = expect_refused({1, 2}, {Vec2(0, 0), Vec2(1, 0)}, {{2, 1}});
  EXPECT_EQ(e.rule(), FormationRule::TooFewAgents);
  EXPECT_THAT(e.what(), HasSubstr("got 2"));
}

TEST(Formation, RejectsSelfLoop) {
  const FormationError e =
      expect_refused(kIds, kSquare, {{1, 2}, {2, 3}, {3, 3}, {4, 1}, {4, 3}});
  EXPECT_EQ(e.rule(), FormationRule::BadEdge);
  EXPECT_THAT(e.what(), HasSubstr("3 -> 3"));
}

TEST(Formation, RejectsUnknownId) {
  const FormationError e =
      expect_refused(kIds, kSquare, {{1, 2}, {2, 3}, {3, 1}, {4, 7}, {4, 3}});
  EXPECT_EQ(e.rule(), FormationRule::BadEdge);
  EXPECT_THAT(e.what(), HasSubstr("sheep 7"));
}

TEST(Formation, RejectsRepeatedEdge) {
  const FormationError e =
      expect_refused(kIds, kSquare, {{1, 2}, {2, 3}, {1, 2}, {4, 1}, {4, 3}});
  EXPECT_EQ(e.rule(), FormationRule::BadEdge);
}

TEST(Formation, RejectsEdgeAndItsReverse) {
  const FormationError e =
      expect_refused(kIds, kSquare, {{1, 2}, {2, 3}, {2, 1}, {4, 1}, {4, 3}});
  EXPECT_EQ(e.rule(), FormationRule::BadEdge);
  EXPECT_THAT(e.what(), HasSubstr("2 -> 1"));
  EXPECT_THAT(e.what(), HasSubstr("1 -> 2"));
}

TEST(Formation, RejectsWrongEdgeCount) {
  IdEdges edges = kOpenFieldEdges;
  edges.push_back({2, 4});  // the sixth edge: K4
  const FormationError e = expect_refused(kIds, kSquare, edges);
  EXPECT_EQ(e.rule(), FormationRule::EdgeCount);
  EXPECT_THAT(e.what(), HasSubstr("5 edges, got 6"));
}

TEST(Formation, RejectsTooFewEdges) {
  const FormationError e = expect_refused(kIds, kSquare, {{1, 2}, {2, 3}, {3, 1}, {4, 1}});
  EXPECT_EQ(e.rule(), FormationRule::EdgeCount);
  EXPECT_THAT(e.what(), HasSubstr("got 4"));
}

TEST(Formation, RejectsOverBracedSubgraph) {
  // 5 sheep, 7 = 2N-3 edges, but 1..4 form K4 (6 > 5 edges) and 5 hangs on one edge.
  const std::vector<int> ids{1, 2, 3, 4, 5};
  const std::vector<Vec2> pos{kSquare[0], kSquare[1], kSquare[2], kSquare[3], Vec2(0, 0)};
  const IdEdges edges{{1, 2}, {1, 3}, {2, 3}, {2, 4}, {3, 4}, {4, 1}, {5, 1}};
  const FormationError e = expect_refused(ids, pos, edges);
  EXPECT_EQ(e.rule(), FormationRule::Laman);
  EXPECT_THAT(e.what(), HasSubstr("{1, 2, 3, 4}"));
  EXPECT_THAT(e.what(), HasSubstr("6 edges"));
}

TEST(Formation, RejectsOutDegreeThree) {
  // K4 minus 1-3 (Laman), but 4 follows all three others.
  const FormationError e =
      expect_refused(kIds, kSquare, {{4, 1}, {4, 2}, {4, 3}, {1, 2}, {2, 3}});
  EXPECT_EQ(e.rule(), FormationRule::OutDegree);
  EXPECT_THAT(e.what(), HasSubstr("sheep 4 has out-degree 3"));
}

TEST(Formation, RejectsOutDegreeOneSheepOutsideACycle) {
  // 1 -> 2 -> 3 -> 4: sheep 3's single edge leaves the trio {1, 2, 3}.
  const FormationError e =
      expect_refused(kIds, kSquare, {{1, 2}, {2, 3}, {3, 4}, {4, 1}, {4, 2}});
  EXPECT_EQ(e.rule(), FormationRule::Structure);
  EXPECT_THAT(e.what(), HasSubstr("1, 2, 3"));
}

TEST(Formation, RejectsFirstFollowerNotFollowingTheLeader) {
  // 1 has out-degree 0, 2 has out-degree 1 but follows 3 instead of 1.
  const FormationError e =
      expect_refused(kIds, kSquare, {{2, 3}, {3, 1}, {3, 4}, {4, 1}, {4, 2}});
  EXPECT_EQ(e.rule(), FormationRule::Structure);
  EXPECT_THAT(e.what(), HasSubstr("sheep 2"));
}

TEST(Formation, RejectsCollinearPositions) {
  const std::vector<Vec2> line{Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)};
  const FormationError e = expect_refused(kIds, line, kOpenFieldEdges);
  EXPECT_EQ(e.rule(), FormationRule::Degenerate);
}

TEST(Formation, RejectsFollowerExactlyBetweenItsTargets) {
  // 4 is the midpoint of 1 and 3: its two edges are parallel and it can move sideways.
  const std::vector<Vec2> pos{Vec2(0, 0), Vec2(1, 1), Vec2(2, 0), Vec2(1, 0)};
  const FormationError e = expect_refused(kIds, pos, kOpenFieldEdges);
  EXPECT_EQ(e.rule(), FormationRule::Degenerate);
  EXPECT_THAT(e.what(), HasSubstr("rank 4"));
}

TEST(Formation, ChecksRulesInOrder) {
  // Too few edges and an out-degree 3: the edge count is reported first.
  const FormationError e = expect_refused(kIds, kSquare, {{4, 1}, {4, 2}, {4, 3}});
  EXPECT_EQ(e.rule(), FormationRule::EdgeCount);
}

TEST(Formation, RejectsMismatchedInput) {
  EXPECT_THROW(make_formation(kIds, {Vec2(0, 0)}, kOpenFieldEdges), std::invalid_argument);
  EXPECT_THROW(make_formation({1, 2, 2, 4}, kSquare, kOpenFieldEdges), std::invalid_argument);
}

// --- is_laman ----------------------------------------------------------------

TEST(Laman, K4MinusAnEdgeIsMinimallyRigid) {
  EXPECT_TRUE(is_laman(4, {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}}));
}

TEST(Laman, K4HasOneEdgeTooMany) {
  EXPECT_FALSE(is_laman(4, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}));
}

TEST(Laman, RightCountButDoubledUpSubgraph) {
  // 7 = 2*5 - 3 edges, but K4 on 0..3 and vertex 4 attached by a single edge.
  EXPECT_FALSE(is_laman(5, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}, {4, 0}}));
}

TEST(Laman, LargerMinimallyRigidGraph) {
  // Henneberg: a triangle, then each new vertex joined to two earlier ones.
  EXPECT_TRUE(is_laman(6, {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 1}, {4, 3}, {4, 2}, {5, 4}, {5, 0}}));
  // The triangular prism: 9 = 2*6 - 3 edges, minimally rigid but not built by type-I steps only.
  EXPECT_TRUE(is_laman(6, {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}}));
}

TEST(Laman, SmallCases) {
  EXPECT_TRUE(is_laman(1, {}));
  EXPECT_TRUE(is_laman(2, {{0, 1}}));
  EXPECT_FALSE(is_laman(2, {}));
  EXPECT_TRUE(is_laman(3, {{0, 1}, {1, 2}, {2, 0}}));
  EXPECT_FALSE(is_laman(3, {{0, 1}, {0, 1}, {1, 2}}));  // a doubled edge leaves 2 dangling
}

TEST(Laman, RejectsBadVertices) {
  EXPECT_FALSE(is_laman(3, {{0, 1}, {1, 3}, {2, 0}}));
  EXPECT_FALSE(is_laman(3, {{0, 1}, {1, 1}, {2, 0}}));
}

// --- rigidity_rank ---------------------------------------------------------------

TEST(RigidityRank, TriangleHasFullRank) {
  EXPECT_EQ(rigidity_rank({Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}, {{0, 1}, {1, 2}, {2, 0}}), 3);
}

TEST(RigidityRank, CollinearTriangleIsRankDeficient) {
  // All rows have only x entries, and the 0-2 row is twice the sum of the other two.
  EXPECT_EQ(rigidity_rank({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}, {{0, 1}, {1, 2}, {2, 0}}), 2);
}

TEST(RigidityRank, OpenFieldSquare) {
  EXPECT_EQ(rigidity_rank(kSquare, {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}}), 5);
}

TEST(RigidityRank, ScaleDoesNotMatter) {
  std::vector<Vec2> tiny;
  for (const Vec2& p : kSquare) tiny.push_back(1e-6 * p);
  EXPECT_EQ(rigidity_rank(tiny, {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}}), 5);
}

TEST(RigidityRank, NoEdgesHasRankZero) { EXPECT_EQ(rigidity_rank(kSquare, {}), 0); }

}  // namespace
}  // namespace herd
