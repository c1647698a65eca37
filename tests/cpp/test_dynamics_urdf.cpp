// Loading URDF: the built-in humanoid's contents, and clear errors for malformed files.
#include <catch2/catch.hpp>

#include <dbm/dynamics/model.hpp>
#include <dbm/dynamics/robots.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

#include "dynamics_test_helpers.hpp"

using dbm::Model;

namespace {

// A two-link arm; pieces can be replaced to break it in one specific way.
std::string twoLinkUrdf(
    const std::string& link2_inertial =
        R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
    const std::string& joint_type = "revolute", const std::string& child = "link2", const std::string& extra = "") {
  return R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="link1"><inertial><mass value="2.0"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial></link>
  <link name="link2">)" +
         link2_inertial + R"(</link>
  <joint name="joint1" type=")" +
         joint_type + R"(">
    <parent link="link1"/><child link=")" +
         child + R"("/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>)" +
         extra + R"(
</robot>)";
}

void requireErrorMentions(const std::string& xml, const std::string& needle) {
  try {
    (void)Model::fromUrdfString(xml);
    FAIL("expected std::invalid_argument mentioning '" << needle << "'");
  } catch (const std::invalid_argument& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(needle) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("a well-formed URDF gives the expected tree", "[dynamics][urdf]") {
  const Model model = Model::fromUrdfString(twoLinkUrdf());
  CHECK(model.nq == 8);
  CHECK(model.nv == 7);
  CHECK(model.jointNames() == std::vector<std::string>{"root_joint", "joint1"});
  CHECK(model.jointQIndex("joint1") == 7);
  CHECK(model.jointVIndex("joint1") == 6);
  CHECK(model.total_mass == Approx(3.0));
  CHECK(model.lower_position_limit[7] == -1.0);
  CHECK(model.effort_limit[6] == 10.0);
  CHECK(model.velocity_limit[6] == 2.0);
  const Model fixed = Model::fromUrdfString(twoLinkUrdf(), dbm::UrdfOptions{false});
  CHECK(fixed.nq == 1);
  CHECK(fixed.nv == 1);
  CHECK(fixed.total_mass == Approx(1.0));  // link1 is welded to the world
}

TEST_CASE("fixed joints merge into the parent body and keep their frames", "[dynamics][urdf]") {
  const std::string tool = R"(
  <link name="tool"><inertial><origin xyz="0 0 0.1"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="tool_joint" type="fixed"><parent link="link2"/><child link="tool"/><origin xyz="0 0 0.2"/></joint>)";
  const Model model = Model::fromUrdfString(twoLinkUrdf(
      R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
      "revolute", "link2", tool));
  CHECK(model.njoints == 3);
  CHECK(model.inertias[2].mass == Approx(1.5));
  CHECK(model.inertias[2].com.z() == Approx(0.5 * 0.3 / 1.5));
  const dbm::Frame& frame = model.frames[model.frameId("tool")];
  CHECK(frame.joint == 2);
  CHECK(frame.placement.translation.z() == Approx(0.2));
  CHECK(model.hasFrame("tool_joint"));
}

TEST_CASE("continuous and prismatic joints", "[dynamics][urdf]") {
  const Model cont = Model::fromUrdfString(twoLinkUrdf(
      R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
      "continuous"));
  CHECK(cont.nq == 8);  // one angle, unlike Pinocchio's (cos, sin)
  CHECK(std::isinf(cont.upper_position_limit[7]));
  const Model prism = Model::fromUrdfString(twoLinkUrdf(
      R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
      "prismatic"));
  CHECK(prism.joint_types[2] == dbm::JointType::Prismatic);
}

TEST_CASE("malformed URDFs give errors that name the culprit", "[dynamics][urdf]") {
  SECTION("missing file") {
    try {
      (void)Model::fromUrdf("/nonexistent/robot.urdf");
      FAIL("no exception");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("/nonexistent/robot.urdf") != std::string::npos);
    }
  }
  SECTION("bad XML") { requireErrorMentions("<robot name='x'><link name='a'>", "invalid URDF"); }
  SECTION("not a robot") { requireErrorMentions("<hello/>", "invalid URDF"); }
  SECTION("missing mass") {
    requireErrorMentions(
        twoLinkUrdf(R"(<inertial><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"),
        "link2");
  }
  SECTION("negative mass") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="-1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"),
        "link 'link2' has non-positive mass -1");
  }
  SECTION("zero mass with an inertia") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"),
        "link 'link2' has non-positive mass 0");
  }
  SECTION("inertia not positive definite") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1"/><inertia ixx="0.1" ixy="0.5" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"),
        "link 'link2' has an inertia that is not positive definite");
  }
  SECTION("inertia violating the triangle inequality") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial>)"),
        "triangle inequality");
  }
  SECTION("unknown joint type") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
            "wobbly"),
        "joint1");
  }
  SECTION("unsupported joint type") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
            "planar"),
        "joint 'joint1' is planar");
  }
  SECTION("missing link") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
            "revolute", "ghost"),
        "ghost");
  }
  SECTION("a loop") {
    const std::string loop = R"(
  <joint name="closing" type="revolute"><parent link="link2"/><child link="link1"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)";
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
            "revolute", "link2", loop),
        "closes a kinematic loop");
  }
  SECTION("a link with two parents") {
    const std::string second = R"(
  <link name="link3"/>
  <joint name="second_parent" type="fixed"><parent link="link3"/><child link="link2"/></joint>)";
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
            "revolute", "link2", second),
        "link 'link2' is the child of two joints");
  }
  SECTION("lower limit above upper") {
    std::string xml = twoLinkUrdf();
    xml.replace(xml.find("lower=\"-1\""), 10, "lower=\"2\"");
    requireErrorMentions(xml, "joint1");
  }
  SECTION("contact site on an unknown frame") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
            "revolute", "link2", R"(<dbm_contact name="pad" frame="nowhere" vertices="0 0"/>)"),
        "nowhere");
  }
  SECTION("contact site with odd vertices") {
    requireErrorMentions(
        twoLinkUrdf(
            R"(<inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)",
            "revolute", "link2", R"(<dbm_contact name="pad" frame="link2" vertices="0 0 1; 2 3"/>)"),
        "pad");
  }
}

TEST_CASE("the built-in humanoid", "[dynamics][humanoid]") {
  const Model& model = dbm::test::humanoidModel();
  CHECK(model.nq == 34);
  CHECK(model.nv == 33);
  CHECK(model.njoints == 29);  // world + free joint + 27
  CHECK(model.floating_base);
  CHECK(model.total_mass == Approx(75.0));
  for (const char* knee : {"left_knee", "right_knee", "left_ankle_pitch", "right_ankle_roll"})
    CHECK(model.effort_limit[model.jointVIndex(knee)] == Approx(130.0));
  for (const char* frame : {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"}) {
    INFO(frame);
    CHECK(model.hasFrame(frame));
    CHECK(model.contactSite(frame).frame == frame);
  }
  CHECK(model.contactSite("left_sole").vertices.rows() == 5);
  CHECK(model.contactSite("left_hand_contact").vertices.rows() == 1);
  // The soles are mirror images.
  const dbm::MatrixX2d left = model.contactSite("left_sole").vertices;
  const dbm::MatrixX2d right = model.contactSite("right_sole").vertices;
  CHECK(left.col(0).sum() == Approx(right.col(0).sum()));
  CHECK(left.col(1).sum() == Approx(-right.col(1).sum()));
  CHECK_THAT(dbm::humanoidUrdfPath(), Catch::Matchers::EndsWith("robots/humanoid.urdf"));
}

TEST_CASE("user frames", "[dynamics][urdf]") {
  Model model = dbm::test::humanoidModel();
  dbm::Transform offset;
  offset.translation << 0.1, 0.0, 0.0;
  const int id = model.addFrame("toe_tip", "left_sole", offset);
  CHECK(model.frameId("toe_tip") == id);
  CHECK(model.frames[id].joint == model.frames[model.frameId("left_sole")].joint);
  CHECK_THROWS_AS(model.addFrame("toe_tip", "left_sole", offset), std::invalid_argument);
  CHECK_THROWS_WITH(model.addFrame("x", "no_such_frame", offset), Catch::Contains("no_such_frame"));
  CHECK_THROWS_WITH(model.frameId("nope"), Catch::Contains("unknown frame 'nope'"));
  CHECK_THROWS_WITH(model.jointId("nope"), Catch::Contains("unknown joint 'nope'"));
}

TEST_CASE("the humanoid's location can be overridden", "[dynamics][humanoid]") {
  const std::string found = dbm::humanoidUrdfPath();
  ::setenv("DBM_HUMANOID_URDF", "/nonexistent/humanoid.urdf", 1);
  CHECK_THROWS_WITH(dbm::humanoidUrdfPath(), Catch::Contains("/nonexistent/humanoid.urdf"));
  ::setenv("DBM_HUMANOID_URDF", found.c_str(), 1);
  CHECK(dbm::humanoidUrdfPath() == found);
  ::unsetenv("DBM_HUMANOID_URDF");
  ::setenv("DBM_DATA_DIR", "/nonexistent", 1);
  CHECK(dbm::humanoidUrdfPath() == found);  // falls through to the installed or source copy
  ::unsetenv("DBM_DATA_DIR");
}
