// The world of surfaces, the section 5.2 contact planner on its scene (the paper's story, and no
// reordering without the patch), the section 5.1 phases, the plan's JSON and bad input.
#include <catch2/catch.hpp>

#include <dbm/feasibility/motion_checker.hpp>

#include "test_planning_helpers.hpp"

#include <stdexcept>

namespace {

using dbm::planning::ContactPlan;
using dbm::planning::World;
using dbm::test::humanoidModel;

Eigen::MatrixXd square(double half) {
  Eigen::MatrixXd v(4, 2);
  v << -half, -half, half, -half, half, half, -half, half;
  return v;
}

template <class F>
void throwsNaming(F&& f, const std::string& needle) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(needle) != std::string::npos);
    return;
  }
  FAIL("no std::invalid_argument mentioning " << needle);
}

// The index of the first step at or after `from` moving `limb` (-1: none).
int nextStepOf(const ContactPlan& plan, const std::string& limb, std::size_t from) {
  for (std::size_t i = from; i < plan.steps.size(); ++i)
    if (plan.steps[i].limb == limb) return static_cast<int>(i);
  return -1;
}

// Every step's posture verified, its limb on the surface it names, and its margin before >= 0.
void checkSteps(const ContactPlan& plan, const World& world) {
  for (const auto& step : plan.steps) {
    INFO(step.limb << " -> " << step.surface);
    CHECK(step.posture.success);
    CHECK(step.margin_before >= 0.0);
    const auto on = world.surfaceAt(step.target.referencePoint());
    REQUIRE(on.has_value());
    CHECK(world.surfaces()[*on].name == step.surface);
    CHECK(step.target.contact.cone().mu() == world.surfaces()[*on].mu);
  }
}

}  // namespace

TEST_CASE("world: surfaces, the surface under a point, bad polygons", "[planning]") {
  World world;
  world.addSurface("floor", square(1.0), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.8);
  Eigen::MatrixXd clockwise = square(0.1).colwise().reverse();
  world.addSurface("patch", clockwise, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.2);
  const Eigen::Matrix3d wall = dbm::test::rotationAbout(Eigen::Vector3d::UnitY(), -1.5707963267948966);
  world.addSurface("wall", square(0.5), wall, Eigen::Vector3d(2.0, 0.0, 0.5), 0.5);
  // Stored counter-clockwise whatever the given order.
  const auto& patch = world.surface("patch");
  CHECK((patch.vertices.row(1) - patch.vertices.row(0)).x() * (patch.vertices.row(2) - patch.vertices.row(1)).y() -
            (patch.vertices.row(1) - patch.vertices.row(0)).y() * (patch.vertices.row(2) - patch.vertices.row(1)).x() >
        0.0);
  CHECK(world.surfaces()[*world.surfaceAt(Eigen::Vector3d(0.5, 0.5, 0.0))].name == "floor");
  CHECK(world.surfaces()[*world.surfaceAt(Eigen::Vector3d(0.05, 0.0, 0.0))].name == "patch");  // laid on top
  CHECK(world.surfaces()[*world.surfaceAt(Eigen::Vector3d(2.0, 0.2, 0.6))].name == "wall");
  CHECK_FALSE(world.surfaceAt(Eigen::Vector3d(0.5, 0.5, 0.1)).has_value());  // above the floor
  CHECK_FALSE(world.surfaceAt(Eigen::Vector3d(1.5, 0.0, 0.0)).has_value());  // beside it
  CHECK(world.largestMu() == 0.8);

  throwsNaming(
      [&] { world.addSurface("floor", square(1.0), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.8); },
      "already");
  Eigen::MatrixXd dent(5, 2);
  dent << 0, 0, 1, 0, 0.5, 0.2, 1, 1, 0, 1;
  throwsNaming([&] { world.addSurface("dent", dent, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.8); },
               "convex");
  Eigen::MatrixXd star(5, 2);
  for (int i = 0; i < 5; ++i) star.row(i) << std::cos(4 * 3.14159265 * i / 5), std::sin(4 * 3.14159265 * i / 5);
  throwsNaming([&] { world.addSurface("star", star, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.8); },
               "convex");
  Eigen::MatrixXd bent(4, 3);
  bent << 0, 0, 0, 1, 0, 0, 1, 1, 0.01, 0, 1, 0;
  throwsNaming([&] { world.addSurface("bent", bent, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.8); },
               "not planar");
  throwsNaming(
      [&] {
        world.addSurface("line", square(1.0).topRows(2), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.8);
      },
      "at least 3");
  throwsNaming(
      [&] { world.addSurface("slip", square(1.0), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.0); },
      "mu of surface 'slip'");
  throwsNaming(
      [&] { world.addSurface("skew", square(1.0), 2.0 * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.5); },
      "not a rotation");
  throwsNaming(
      [&] {
        world.addSurface("nan", square(1.0), Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, std::nan(""), 0), 0.5);
      },
      "position of surface 'nan'");
  Eigen::MatrixXd nanVertex = square(1.0);
  nanVertex(2, 1) = std::nan("");
  throwsNaming([&] { world.addSurface("nanv", nanVertex, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.5); },
               "vertices of surface 'nanv'");
  throwsNaming([&] { world.surface("roof"); }, "roof");
}

TEST_CASE("planner: the section 5.2 story on the slope with a mu = 0.2 patch", "[planning]") {
  const dbm::Model& model = humanoidModel();
  const auto scene = dbm::planning::slopeScene(model, 0.2);
  const ContactPlan plan = scene.plan(model);
  INFO(plan.reason);
  REQUIRE(plan.complete);
  REQUIRE(plan.steps.size() == 14);
  checkSteps(plan, scene.world);

  // The right hand lands on the patch; the left hand is not lifted until it has moved off it.
  int onPatch = -1;
  for (std::size_t i = 0; i < plan.steps.size(); ++i)
    if (plan.steps[i].limb == "right_hand_contact" && plan.steps[i].surface == "patch") {
      onPatch = static_cast<int>(i);
      break;
    }
  REQUIRE(onPatch >= 0);
  const int rightOff = nextStepOf(plan, "right_hand_contact", onPatch + 1);
  const int leftNext = nextStepOf(plan, "left_hand_contact", onPatch + 1);
  REQUIRE(rightOff > onPatch);
  REQUIRE(leftNext > rightOff);
  CHECK(plan.steps[rightOff].surface != "patch");
  CHECK(plan.steps[rightOff].reordered);
  CHECK(plan.steps[rightOff].reason.rfind("left_hand_contact cannot be lifted", 0) == 0);
  CHECK(plan.steps[rightOff].reason.find("right_hand_contact on 'patch'") != std::string::npos);

  // Later the left hand lands on it: the right foot may move, the left foot may not until the
  // left hand has left it.
  int leftOnPatch = -1;
  for (std::size_t i = leftNext; i < plan.steps.size(); ++i)
    if (plan.steps[i].limb == "left_hand_contact" && plan.steps[i].surface == "patch") {
      leftOnPatch = static_cast<int>(i);
      break;
    }
  REQUIRE(leftOnPatch >= 0);
  const int leftOff = nextStepOf(plan, "left_hand_contact", leftOnPatch + 1);
  REQUIRE(leftOff > leftOnPatch);
  const int rightFoot = nextStepOf(plan, "right_sole", leftOnPatch + 1);
  const int leftFoot = nextStepOf(plan, "left_sole", leftOnPatch + 1);
  CHECK(rightFoot > leftOnPatch);
  CHECK(rightFoot < leftOff);
  CHECK_FALSE(plan.steps[rightFoot].reordered);
  CHECK(leftFoot > leftOff);
  CHECK(plan.steps[leftOff].reordered);
  CHECK(plan.steps[leftOff].reason.rfind("left_sole cannot be lifted", 0) == 0);
  CHECK(plan.steps[leftOff].reason.find("left_hand_contact on 'patch'") != std::string::npos);

  // Those are the only changes of order.
  int reordered = 0;
  for (const auto& s : plan.steps) reordered += s.reordered;
  CHECK(reordered == 2);
}

TEST_CASE("planner: with mu = 0.8 everywhere the cycle is never reordered", "[planning]") {
  const dbm::Model& model = humanoidModel();
  const auto scene = dbm::planning::slopeScene(model, 0.8);
  const ContactPlan plan = scene.plan(model);
  INFO(plan.reason);
  REQUIRE(plan.complete);
  checkSteps(plan, scene.world);
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    CHECK_FALSE(plan.steps[i].reordered);
    CHECK(plan.steps[i].reason.empty());
    CHECK(plan.steps[i].limb == scene.cycle[i % scene.cycle.size()]);
  }
}

TEST_CASE("planner: the section 5.1 phases are statically feasible and the edge is needed", "[planning]") {
  const dbm::Model& model = humanoidModel();
  const auto scene = dbm::planning::rampScene(model);
  const ContactPlan plan = scene.plan(model);
  INFO(plan.reason);
  REQUIRE(plan.complete);
  REQUIRE(plan.steps.size() == scene.phases.size());
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    INFO(scene.phases[i].description);
    const auto& step = plan.steps[i];
    REQUIRE(step.posture.success);
    const dbm::Stance stance = dbm::planning::makeStance(scene.phases[i].contacts);
    dbm::MotionDemand demand;
    demand.mass = model.total_mass;
    demand.com = step.posture.com;
    CHECK(dbm::checkMotion(stance, demand).feasible);
    bool line = false;
    for (const auto& c : scene.phases[i].contacts) line = line || c.contact.kind() == dbm::ContactKind::Line;
    if (line) {
      // Without the left foot's front edge the rest cannot hold the robot in that posture.
      CHECK_FALSE(dbm::checkMotion(stance.without("left_sole"), demand).feasible);
    }
  }
  // One limb per step: the hands reach the handlebars one after the other.
  const std::vector<std::string> limbs = {"left_sole",  "left_sole",  "left_hand_contact", "right_hand_contact",
                                          "right_sole", "right_sole", "left_sole",         "left_sole"};
  const std::vector<std::string> surfaces = {"", "ramp", "handlebars", "handlebars", "", "top", "", "top"};
  REQUIRE(plan.steps.size() == limbs.size());
  for (std::size_t i = 0; i < limbs.size(); ++i) {
    CHECK(plan.steps[i].limb == limbs[i]);
    CHECK(plan.steps[i].surface == surfaces[i]);
  }
}

TEST_CASE("planner: a phase placing two limbs at once is refused", "[planning]") {
  const dbm::Model& model = humanoidModel();
  const auto scene = dbm::planning::rampScene(model);
  // Both hands on the handlebars in one phase: the step would make only the first one's contact.
  std::vector<dbm::planning::Phase> phases(scene.phases.begin(), scene.phases.begin() + 2);
  phases.push_back(scene.phases[3]);
  phases.back().description = "both hands";
  const std::string message =
      "phase 2 ('both hands') places both left_hand_contact and right_hand_contact: one limb per phase";
  CHECK_THROWS_WITH(dbm::planning::planPhases(model, scene.world, scene.start, phases, scene.options), message);
  CHECK_THROWS_AS(dbm::planning::planPhases(model, scene.world, scene.start, phases, scene.options),
                  std::invalid_argument);
}

TEST_CASE("planner: the plan as JSON", "[planning]") {
  const dbm::Model& model = humanoidModel();
  auto scene = dbm::planning::slopeScene(model, 0.2);
  scene.steps = 2;
  const ContactPlan plan = scene.plan(model);
  const std::string json = plan.toJson();
  for (const char* key :
       {"\"complete\": true", "\"steps\": [", "\"limb\": \"right_hand_contact\"", "\"surface\": \"patch\"",
        "\"reordered\": true", "\"margin_before\": ", "\"q\": [", "\"start_q\": ["})
    CHECK(json.find(key) != std::string::npos);
  // Balanced brackets, and no bare inf or nan outside strings (JSON has neither).
  int depth = 0, lowest = 0;
  bool inString = false;
  std::string bare;
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '"' && (i == 0 || json[i - 1] != '\\')) inString = !inString;
    if (inString) continue;
    depth += (json[i] == '{' || json[i] == '[') - (json[i] == '}' || json[i] == ']');
    lowest = std::min(lowest, depth);
    bare += json[i];
  }
  CHECK(lowest == 0);
  CHECK(depth == 0);
  CHECK(bare.find("inf") == std::string::npos);
  CHECK(bare.find("nan") == std::string::npos);
  CHECK_THROWS_WITH(plan.toJson("/nonexistent/dir/plan.json"), Catch::Contains("cannot write"));
}

TEST_CASE("planner: bad input names the bad value", "[planning]") {
  const dbm::Model& model = humanoidModel();
  const auto scene = dbm::planning::slopeScene(model, 0.2);
  auto plan = [&](const std::vector<std::string>& cycle, double stride, int steps,
                  const dbm::planning::PlannerOptions& options) {
    return dbm::planning::planContacts(model, scene.world, scene.start, cycle, stride, steps, options);
  };
  throwsNaming([&] { plan({}, 0.15, 2, scene.options); }, "cycle must not be empty");
  throwsNaming([&] { plan({"right_hand_contact", "tail"}, 0.15, 2, scene.options); }, "'tail'");
  throwsNaming([&] { plan(scene.cycle, 0.0, 2, scene.options); }, "stride");
  throwsNaming([&] { plan(scene.cycle, std::nan(""), 2, scene.options); }, "stride");
  throwsNaming([&] { plan(scene.cycle, 0.15, -1, scene.options); }, "steps");
  auto options = scene.options;
  options.com_lean.y() = std::nan("");
  throwsNaming([&] { plan(scene.cycle, 0.15, 2, options); }, "com_lean");
  options = scene.options;
  options.direction.x() = std::nan("");
  throwsNaming([&] { plan(scene.cycle, 0.15, 2, options); }, "direction");
  auto start = scene.start;
  start[0].site = "left_ear";
  throwsNaming([&] { dbm::planning::planContacts(model, scene.world, start, scene.cycle, 0.15, 2, scene.options); },
               "left_ear");
  throwsNaming([&] { dbm::planning::slopeScene(model, 0.0); }, "patch_mu");
  CHECK(plan(scene.cycle, 0.15, 0, scene.options).steps.empty());
}
