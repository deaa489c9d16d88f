#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "core/surfel/synthetic_superpixels.h"
#include "reefmap/core/surfel/association.h"
#include "reefmap/core/surfel/surfel_fusion.h"
#include "reefmap/core/surfel/surfel_pruning.h"

namespace reefmap {
namespace {

using testing::MakePlaneSuperpixels;
using testing::SmallCamera;

// The obvious version of association + eq. 4.3 fusion + initialisation + free-space removal, in
// double precision over a plain vector: the reference the fast implementation is checked against.
struct RefSurfel {
  Eigen::Vector3d p, n;
  double radius, weight;
  int count;
};

void ReferenceIntegrate(const SuperpixelImage& image, const PinholeCamera& cam, const SE3d& T_W_C,
                        const SurfelFusionOptions& o, std::vector<RefSurfel>* surfels) {
  const SE3d T_C_W = Inverse(T_W_C);
  std::vector<bool> matched(image.superpixels.size(), false);
  std::vector<bool> remove(surfels->size(), false);
  std::vector<int> match(surfels->size(), -1);
  for (std::size_t i = 0; i < surfels->size(); ++i) {
    const RefSurfel& s = (*surfels)[i];
    const Eigen::Vector3d p_C = T_C_W * s.p;
    if (p_C.z() < o.min_depth_m || p_C.z() > o.max_depth_m) continue;
    const int u = static_cast<int>(std::floor(cam.fx * p_C.x() / p_C.z() + cam.cx + 0.5));
    const int v = static_cast<int>(std::floor(cam.fy * p_C.y() / p_C.z() + cam.cy + 0.5));
    if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
    const int k = image.assignment[v * cam.width + u];
    if (k < 0 || !IsUsableSuperpixel(image.superpixels[k], o)) continue;
    const Superpixel& sp = image.superpixels[k];
    const Eigen::Vector3d n = sp.n_C.cast<double>(), q = sp.p_C.cast<double>();
    const Eigen::Vector3d ray = p_C / p_C.z();
    double z_meas = sp.mean_depth_m;
    if (std::abs(n.dot(ray)) > 0.1 * ray.norm() && n.dot(q) / n.dot(ray) > 0) {
      z_meas = n.dot(q) / n.dot(ray);
    }
    const double tol = std::max<double>(
        o.min_depth_tolerance_m, o.disparity_error_px * z_meas * z_meas / (o.baseline_m * cam.fx));
    if (p_C.z() - z_meas < -o.free_space_tolerance_factor * tol) {
      remove[i] = true;
      continue;
    }
    if (std::abs(p_C.z() - z_meas) > tol) continue;
    if ((T_C_W.linear() * s.n).dot(n) < std::cos(o.max_normal_angle_deg * M_PI / 180.0)) continue;
    match[i] = k;
    matched[k] = true;
  }
  std::vector<RefSurfel> out;
  for (std::size_t i = 0; i < surfels->size(); ++i) {
    RefSurfel s = (*surfels)[i];
    if (remove[i]) continue;
    if (match[i] >= 0) {
      const Superpixel& sp = image.superpixels[match[i]];
      const double w = std::min(1.0, 1.0 / (sp.p_C.z() * sp.p_C.z()));
      s.p = (s.p * s.weight + (T_W_C * sp.p_C.cast<double>()) * w) / (s.weight + w);
      s.n = (s.n * s.weight + T_W_C.linear() * sp.n_C.cast<double>() * w).normalized();
      s.weight += w;
      s.count += 1;
      s.radius = std::min<double>(s.radius, sp.radius_m);
    }
    out.push_back(s);
  }
  for (std::size_t k = 0; k < image.superpixels.size(); ++k) {
    const Superpixel& sp = image.superpixels[k];
    if (matched[k] || !IsUsableSuperpixel(sp, o)) continue;
    out.push_back({T_W_C * sp.p_C.cast<double>(), T_W_C.linear() * sp.n_C.cast<double>(),
                   sp.radius_m, std::min(1.0, 1.0 / (sp.p_C.z() * sp.p_C.z())), 1});
  }
  *surfels = out;
}

// Returns the number of surfels removed as free-space violations.
std::size_t FastIntegrate(const SuperpixelImage& image, const PinholeCamera& cam, const SE3d& T_W_C,
                          const SurfelFusionOptions& o, SurfelMap* map) {
  SurfelAssociation association;
  AssociateSurfels(*map, image, cam, T_W_C, o, &association);
  const FusionCounts counts = FuseAssociatedSurfels(association, image, T_W_C, 0, o, map);
  InitialiseSurfels(association, image, T_W_C, 0, o, map);
  return counts.removed_free_space;
}

using Key = std::tuple<float, float, float>;
Key KeyOf(const Eigen::Vector3d& p) {
  // Quantised to 0.1 mm so float and double agree on the ordering.
  return {std::round(p.x() * 1e4f), std::round(p.y() * 1e4f), std::round(p.z() * 1e4f)};
}

TEST(SurfelFusion, FastImplementationMatchesReference) {
  const PinholeCamera cam = SmallCamera();
  SurfelFusionOptions o;
  o.free_space_tolerance_factor = 1.5f;  // the small camera's depth gate is wide
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  const Eigen::Vector3d n_W = Eigen::Vector3d(0.1, -0.2, -1.0).normalized();  // tilted plane
  SurfelMap map;
  std::vector<RefSurfel> reference;
  std::size_t removed = 0;
  for (int frame = 0; frame < 12; ++frame) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    const SE3d T_W_C = MakeSE3(R, Eigen::Vector3d(0.01 * frame, jitter(rng), jitter(rng)));
    // Frames 6–8 see a plane 0.8 m nearer than before: the old surfels now lie behind it
    // (occluded, kept); frame 9 returns to the far plane, so the near surfels become free-space
    // violations.
    const double offset = (frame >= 6 && frame < 9) ? -1.2 : -2.0;
    const SuperpixelImage image = MakePlaneSuperpixels(cam, T_W_C, n_W, offset, 8);
    removed += FastIntegrate(image, cam, T_W_C, o, &map);
    ReferenceIntegrate(image, cam, T_W_C, o, &reference);
    ASSERT_EQ(map.size(), reference.size()) << "frame " << frame;
  }
  std::vector<std::pair<Key, const Surfel*>> fast;
  map.ForEachLive(
      [&](SurfelSlot, const Surfel& s) { fast.emplace_back(KeyOf(s.p_W.cast<double>()), &s); });
  std::vector<std::pair<Key, const RefSurfel*>> ref;
  for (const RefSurfel& s : reference) ref.emplace_back(KeyOf(s.p), &s);
  auto by_key = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::sort(fast.begin(), fast.end(), by_key);
  std::sort(ref.begin(), ref.end(), by_key);
  int max_count = 0;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    const Surfel& f = *fast[i].second;
    const RefSurfel& r = *ref[i].second;
    ASSERT_LT((f.p_W.cast<double>() - r.p).norm(), 1e-4) << "surfel " << i;
    EXPECT_LT((f.n_W.cast<double>() - r.n).norm(), 1e-4) << "surfel " << i;
    EXPECT_EQ(static_cast<int>(f.count), r.count) << "surfel " << i;
    EXPECT_NEAR(f.weight, r.weight, 1e-4) << "surfel " << i;
    EXPECT_NEAR(f.radius_m, r.radius, 1e-6) << "surfel " << i;
    max_count = std::max(max_count, r.count);
  }
  EXPECT_GE(max_count, 6) << "the sequence must exercise repeated fusion";
  EXPECT_GT(removed, 100u) << "the sequence must exercise free-space removal";
}

// The projection runs in chunks on several threads; matches, counts and the free-space list (in
// slot order) must be those of one thread. The map holds a far plane and, seen from elsewhere, a
// near one (many chunks of surfels); the frame sees the far plane, so its surfels are matched and
// the near ones in view are free-space violations.
TEST(SurfelAssociation, AnyThreadCountGivesTheSingleThreadResult) {
  PinholeCamera cam;  // 640×480
  SurfelFusionOptions o;
  o.free_space_tolerance_factor = 1.5f;
  const Eigen::Vector3d n_W = Eigen::Vector3d(0.1, -0.2, -1.0).normalized();
  SurfelMap map;
  const SE3d T_W_C = SE3d::Identity();
  FastIntegrate(MakePlaneSuperpixels(cam, T_W_C, n_W, -2.0, 4), cam, T_W_C, o, &map);
  const SE3d T_W_C1 = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0, 0));
  FastIntegrate(MakePlaneSuperpixels(cam, T_W_C1, n_W, -1.2, 4), cam, T_W_C1, o, &map);
  ASSERT_GT(map.active_slots().size(), 5u * 2048u) << "several chunks of surfels";
  const SE3d T_W_C2 = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.2, 0.05, 0.0));
  const SuperpixelImage far = MakePlaneSuperpixels(cam, T_W_C2, n_W, -2.0, 8);
  SurfelAssociation single;
  AssociateSurfels(map, far, cam, T_W_C2, o, &single, 1);
  ASSERT_GT(single.free_space_violations.size(), 1000u);
  ASSERT_GT(single.num_matched, 1000u);
  for (const int threads : {2, 3, 0}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    SurfelAssociation a;
    AssociateSurfels(map, far, cam, T_W_C2, o, &a, threads);
    EXPECT_EQ(a.match, single.match);
    EXPECT_EQ(a.free_space_violations, single.free_space_violations);
    EXPECT_EQ(a.superpixel_matched, single.superpixel_matched);
    EXPECT_EQ(a.num_in_view, single.num_in_view);
    EXPECT_EQ(a.num_matched, single.num_matched);
    EXPECT_EQ(a.num_matched_superpixels, single.num_matched_superpixels);
  }
}

TEST(SurfelFusion, DepthGateFollowsDisparityTolerance) {
  const PinholeCamera cam = SmallCamera();
  SurfelFusionOptions o;
  const SE3d T_W_C = SE3d::Identity();
  const SuperpixelImage image =
      MakePlaneSuperpixels(cam, T_W_C, Eigen::Vector3d(0, 0, -1), -3.0, 8);
  const float tol = o.DepthTolerance(3.0f, static_cast<float>(cam.fx));
  ASSERT_GT(tol, o.min_depth_tolerance_m) << "test expects the z² term to dominate at 3 m";
  for (float factor : {0.9f, 1.1f}) {
    SurfelMap map;
    Surfel s;
    s.p_W = image.superpixels[10].p_C + Eigen::Vector3f(0, 0, factor * tol);  // behind the plane
    s.n_W = Eigen::Vector3f(0, 0, -1);
    s.radius_m = 1.0f;
    s.weight = 1.0f;
    s.count = 1;
    s.keyframe = 0;
    map.Allocate(s);
    SurfelAssociation a;
    AssociateSurfels(map, image, cam, T_W_C, o, &a);
    EXPECT_EQ(a.num_matched, factor < 1.0f ? 1u : 0u) << "offset " << factor << " tolerances";
    EXPECT_TRUE(a.free_space_violations.empty());
  }
}

TEST(SurfelFusion, NormalGateRejectsTiltedSurfels) {
  const PinholeCamera cam = SmallCamera();
  SurfelFusionOptions o;
  o.max_normal_angle_deg = 20.0f;
  const SuperpixelImage image =
      MakePlaneSuperpixels(cam, SE3d::Identity(), Eigen::Vector3d(0, 0, -1), -2.0, 8);
  for (double angle_deg : {15.0, 25.0}) {
    SurfelMap map;
    Surfel s;
    s.p_W = image.superpixels[20].p_C;
    s.n_W =
        (Eigen::AngleAxisf(static_cast<float>(angle_deg * M_PI / 180), Eigen::Vector3f::UnitX()) *
         Eigen::Vector3f(0, 0, -1));
    s.radius_m = 1.0f;
    s.weight = 1.0f;
    s.count = 1;
    s.keyframe = 0;
    map.Allocate(s);
    SurfelAssociation a;
    AssociateSurfels(map, image, cam, SE3d::Identity(), o, &a);
    EXPECT_EQ(a.num_matched, angle_deg < 20.0 ? 1u : 0u) << angle_deg << " degrees";
  }
}

TEST(SurfelFusion, FreeSpaceViolationRemovesOrDownWeights) {
  const PinholeCamera cam = SmallCamera();
  const SuperpixelImage image =
      MakePlaneSuperpixels(cam, SE3d::Identity(), Eigen::Vector3d(0, 0, -1), -2.0, 8);
  for (FreeSpacePolicy policy :
       {FreeSpacePolicy::kRemove, FreeSpacePolicy::kDownWeight, FreeSpacePolicy::kIgnore}) {
    SurfelFusionOptions o;
    o.free_space = policy;
    SurfelMap map;
    Surfel s;
    s.p_W = image.superpixels[5].p_C * 0.2f;  // 1.6 m in front of the measured wall at 2 m
    s.n_W = Eigen::Vector3f(0, 0, -1);
    s.radius_m = 0.01f;
    s.weight = 0.8f;
    s.count = 4;
    s.keyframe = 0;
    const SurfelSlot slot = map.Allocate(s);
    SurfelAssociation a;
    AssociateSurfels(map, image, cam, SE3d::Identity(), o, &a);
    const FusionCounts counts = FuseAssociatedSurfels(a, image, SE3d::Identity(), 0, o, &map);
    EXPECT_EQ(counts.fused, 0u);
    switch (policy) {
      case FreeSpacePolicy::kRemove:
        EXPECT_EQ(counts.removed_free_space, 1u);
        EXPECT_FALSE(map.IsLive(slot));
        break;
      case FreeSpacePolicy::kDownWeight:
        EXPECT_EQ(counts.down_weighted, 1u);
        EXPECT_FLOAT_EQ(map[slot].weight, 0.8f * o.free_space_down_weight_factor);
        break;
      case FreeSpacePolicy::kIgnore:
        EXPECT_TRUE(map.IsLive(slot));
        EXPECT_FLOAT_EQ(map[slot].weight, 0.8f);
        break;
    }
  }
}

TEST(SurfelFusion, FusionWeightIsInverseSquareDepthCappedAtOne) {
  SurfelFusionOptions o;
  EXPECT_FLOAT_EQ(o.ObservationWeight(0.5f), 1.0f);
  EXPECT_FLOAT_EQ(o.ObservationWeight(2.0f), 0.25f);
  o.weight = FusionWeight::kUnit;
  EXPECT_FLOAT_EQ(o.ObservationWeight(2.0f), 1.0f);
}

TEST(SurfelFusion, EnumNamesRoundTripAndUnknownNamesFail) {
  for (FusionWeight w : {FusionWeight::kInverseSquareDepth, FusionWeight::kUnit}) {
    FusionWeight parsed = w == FusionWeight::kUnit ? FusionWeight::kInverseSquareDepth : FusionWeight::kUnit;
    EXPECT_TRUE(ParseEnum(EnumName(w), &parsed).ok());
    EXPECT_EQ(parsed, w);
  }
  for (FreeSpacePolicy p :
       {FreeSpacePolicy::kRemove, FreeSpacePolicy::kDownWeight, FreeSpacePolicy::kIgnore}) {
    FreeSpacePolicy parsed = p == FreeSpacePolicy::kIgnore ? FreeSpacePolicy::kRemove : FreeSpacePolicy::kIgnore;
    EXPECT_TRUE(ParseEnum(EnumName(p), &parsed).ok());
    EXPECT_EQ(parsed, p);
  }
  EXPECT_STREQ(EnumName(FusionWeight::kInverseSquareDepth), "inverse_square_depth");
  FusionWeight weight{};
  EXPECT_FALSE(ParseEnum("inverse_depth", &weight).ok());
  FreeSpacePolicy policy{};
  EXPECT_FALSE(ParseEnum("delete", &policy).ok());
}

TEST(SurfelFusion, ValidateNamesTheField) {
  SurfelFusionOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.max_depth_m = 0.05f;
  EXPECT_NE(o.Validate().message().find("max_depth_m"), std::string::npos);
  o = SurfelFusionOptions();
  o.baseline_m = 0.0f;
  EXPECT_NE(o.Validate().message().find("baseline_m"), std::string::npos);
}

// Which views contradict a surfel: plane at 2 m, one surfel per case at a superpixel's centre.
TEST(SurfelFusion, ContradictionsAreUnoccludedViewsThatFailAGate) {
  const PinholeCamera cam = SmallCamera();
  SurfelFusionOptions o;
  const SuperpixelImage image =
      MakePlaneSuperpixels(cam, SE3d::Identity(), Eigen::Vector3d(0, 0, -1), -2.0, 8);
  // The depth gate written out: max(2 cm, 1 px · z² / (7.5 cm · fx)) at z = 2 m.
  const float tol = std::max(0.02f, 1.0f * 2.0f * 2.0f / (0.075f * static_cast<float>(cam.fx)));
  struct Case {
    const char* what;
    float dz_tolerances;  // along the optical axis; > 0 is behind the plane
    float tilt_deg;
    bool matched, contradicted, violation;
  };
  const Case cases[] = {
      {"on the plane", 0.0f, 0.0f, true, false, false},
      {"behind the plane (occluded)", 2.0f, 0.0f, false, false, false},
      {"in front, inside the free-space band", -2.0f, 0.0f, false, true, false},
      {"far in front (free-space violation)", -4.0f, 0.0f, false, true, true},
      {"on the plane, normal 15 degrees beyond the gate", 0.0f, o.max_normal_angle_deg + 15.0f,
       false, true, false},
  };
  for (const Case& c : cases) {
    SurfelMap map;
    Surfel s;
    // Moved along its viewing ray, so it stays on the same pixel.
    const Eigen::Vector3f& p_C = image.superpixels[30].p_C;
    s.p_W = p_C * ((p_C.z() + c.dz_tolerances * tol) / p_C.z());
    s.n_W = Eigen::AngleAxisf(c.tilt_deg * static_cast<float>(M_PI) / 180.0f,
                              Eigen::Vector3f::UnitX()) *
            Eigen::Vector3f(0, 0, -1);
    s.radius_m = 0.01f;
    s.weight = 1.0f;
    s.count = 1;
    s.keyframe = 0;
    const SurfelSlot slot = map.Allocate(s);
    SurfelAssociation a;
    AssociateSurfels(map, image, cam, SE3d::Identity(), o, &a);
    EXPECT_EQ(a.num_matched, c.matched ? 1u : 0u) << c.what;
    EXPECT_EQ(a.contradicted.size(), c.contradicted ? 1u : 0u) << c.what;
    EXPECT_EQ(a.free_space_violations.size(), c.violation ? 1u : 0u) << c.what;
    o.free_space = FreeSpacePolicy::kIgnore;  // keep the surfel to read its count
    FuseAssociatedSurfels(a, image, SE3d::Identity(), 0, o, &map);
    o.free_space = FreeSpacePolicy::kRemove;
    EXPECT_EQ(map[slot].contradictions, c.contradicted ? 1u : 0u) << c.what;
  }
}

TEST(SurfelFusion, ContradictionCountSaturates) {
  const PinholeCamera cam = SmallCamera();
  SurfelFusionOptions o;
  o.free_space = FreeSpacePolicy::kIgnore;
  const SuperpixelImage image =
      MakePlaneSuperpixels(cam, SE3d::Identity(), Eigen::Vector3d(0, 0, -1), -2.0, 8);
  SurfelMap map;
  Surfel s;
  s.p_W = image.superpixels[30].p_C * 0.5f;  // 1 m in front of the plane
  s.n_W = Eigen::Vector3f(0, 0, -1);
  s.radius_m = 0.01f;
  s.weight = 1.0f;
  s.count = 1;
  s.keyframe = 0;
  s.contradictions = 254;
  const SurfelSlot slot = map.Allocate(s);
  for (int i = 0; i < 3; ++i) {
    SurfelAssociation a;
    AssociateSurfels(map, image, cam, SE3d::Identity(), o, &a);
    FuseAssociatedSurfels(a, image, SE3d::Identity(), 0, o, &map);
  }
  EXPECT_EQ(map[slot].contradictions, 255u);
}

TEST(SurfelPruning, RuleNamesRoundTripAndWangPresetIsThreeInFive) {
  for (PruningRule r : {PruningRule::kRarelySeen, PruningRule::kContradicted}) {
    PruningRule parsed = r == PruningRule::kRarelySeen ? PruningRule::kContradicted : PruningRule::kRarelySeen;
    EXPECT_TRUE(ParseEnum(EnumName(r), &parsed).ok());
    EXPECT_EQ(parsed, r);
  }
  EXPECT_STREQ(EnumName(PruningRule::kRarelySeen), "rarely_seen");
  PruningRule rule{};
  EXPECT_FALSE(ParseEnum("seldom", &rule).ok());
  const SurfelPruningOptions wang = SurfelPruningOptions::Wang2019();
  EXPECT_EQ(wang.rule, PruningRule::kRarelySeen);
  EXPECT_EQ(wang.min_observations, 3u);
  EXPECT_EQ(wang.window_keyframes, 5u);
  SurfelPruningOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.min_contradictions = 0;
  EXPECT_NE(o.Validate().message().find("min_contradictions"), std::string::npos);
  o.min_contradictions = 256;
  EXPECT_NE(o.Validate().message().find("min_contradictions"), std::string::npos);
}

// The evidence rule keeps a surfel seen once that no later view contradicted; the count rule
// removes it.
TEST(SurfelPruning, ContradictedRuleKeepsUncontradictedRarelySeenSurfels) {
  SurfelMap map;
  Surfel base;
  base.keyframe = base.created_keyframe = 0;
  base.count = 1;
  Surfel unseen_again = base, contradicted_once = base, contradicted_twice = base, confirmed = base;
  contradicted_once.contradictions = 1;
  contradicted_twice.contradictions = 2;
  confirmed.count = 3;
  confirmed.contradictions = 7;
  const SurfelSlot a = map.Allocate(unseen_again), b = map.Allocate(contradicted_once),
                   c = map.Allocate(contradicted_twice), d = map.Allocate(confirmed);
  SurfelPruningOptions o;
  o.rule = PruningRule::kContradicted;
  o.min_observations = 3;
  o.window_keyframes = 5;
  o.min_contradictions = 2;
  EXPECT_EQ(PruneUnstableSurfels(4, o, &map), 0u) << "inside the window";
  EXPECT_EQ(PruneUnstableSurfels(5, o, &map), 1u);
  EXPECT_TRUE(map.IsLive(a));
  EXPECT_TRUE(map.IsLive(b));
  EXPECT_FALSE(map.IsLive(c));
  EXPECT_TRUE(map.IsLive(d)) << "enough observations outweigh contradictions";
  o.rule = PruningRule::kRarelySeen;
  EXPECT_EQ(PruneUnstableSurfels(5, o, &map), 2u);
  EXPECT_FALSE(map.IsLive(a));
  EXPECT_FALSE(map.IsLive(b));
  EXPECT_TRUE(map.IsLive(d));
}

TEST(SurfelPruning, UnstableSurfelsArePrunedAfterTheWindow) {
  SurfelPruningOptions o;
  o.rule = PruningRule::kRarelySeen;
  o.min_observations = 3;
  o.window_keyframes = 4;
  SurfelMap map;
  Surfel weak, strong;
  weak.keyframe = weak.created_keyframe = 2;
  weak.count = 2;
  strong = weak;
  strong.count = 3;
  const SurfelSlot w = map.Allocate(weak);
  const SurfelSlot s = map.Allocate(strong);
  EXPECT_EQ(PruneUnstableActiveSurfels(5, o, &map), 0u) << "only 3 keyframes have passed";
  EXPECT_EQ(PruneUnstableActiveSurfels(6, o, &map), 1u);
  EXPECT_FALSE(map.IsLive(w));
  EXPECT_TRUE(map.IsLive(s));
}

}  // namespace
}  // namespace reefmap
