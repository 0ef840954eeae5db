// Joint maps: the built-in namings, map files and their errors, the kp15
// selection and its phrase availability, gathering the KP joints.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/import/joint_map.h"
#include "engine/kp/catalog.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/conform.h"
#include "engine/motion/skeleton.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Joint;

std::vector<std::string> names_of(std::initializer_list<const char*> list) {
  return std::vector<std::string>(list.begin(), list.end());
}

TEST(JointMap, BuiltInNamings) {
  const auto cmu = names_of({"Hips", "LHipJoint", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RHipJoint",
                             "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "Spine", "Neck", "Neck1", "Head",
                             "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "RightShoulder", "RightArm",
                             "RightForeArm", "RightHand"});
  const kpe::JointMap map = kpe::joint_map_by_name(cmu, "cmu.bvh");
  EXPECT_EQ(map.naming, "cmu");
  EXPECT_EQ(map.source[kpe::index(Joint::neck)], "Neck1");
  EXPECT_EQ(map.source[kpe::index(Joint::left_shoulder)], "LeftArm");
  EXPECT_EQ(map.source[kpe::index(Joint::left_foot)], "LeftToeBase");
  const kpe::KpSelection sel = kpe::select_kp_joints(map, cmu, "cmu.bvh");
  EXPECT_EQ(sel.skeleton->name, "kp15");
  EXPECT_EQ(sel.source_index, (std::vector<int>{0, 2, 7, 3, 8, 5, 10, 13, 16, 20, 14, 17, 21, 18, 22}));

  const auto anatomical = names_of({"Hips", "LeftHip", "LeftKnee", "LeftAnkle", "LeftToe", "RightHip", "RightKnee",
                                    "RightAnkle", "RightToe", "lowerneck", "Neck", "Head", "LeftCollar",
                                    "LeftShoulder", "LeftElbow", "LeftWrist", "RightCollar", "RightShoulder",
                                    "RightElbow", "RightWrist"});
  const kpe::JointMap anat = kpe::joint_map_by_name(anatomical, "131.bvh");
  EXPECT_EQ(anat.naming, "cmu-anatomical");
  EXPECT_EQ(anat.source[kpe::index(Joint::left_shoulder)], "LeftShoulder");
  EXPECT_EQ(anat.source[kpe::index(Joint::neck)], "Neck");

  std::vector<std::string> mixamo;
  for (const char* n : {"Hips", "LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg", "LeftToeBase", "RightToeBase",
                        "Neck", "LeftArm", "RightArm", "Head", "LeftForeArm", "RightForeArm", "LeftHand",
                        "RightHand", "LeftEye", "RightEye"})
    mixamo.push_back(std::string("mixamorig:") + n);
  const kpe::JointMap mix = kpe::joint_map_by_name(mixamo, "mixamo.bvh");
  EXPECT_EQ(mix.naming, "mixamo");
  const kpe::KpSelection mix_sel = kpe::select_kp_joints(mix, mixamo, "mixamo.bvh");
  EXPECT_EQ(mix_sel.skeleton->name, "kp17");
  for (int j = 0; j < kpe::kNumJoints; ++j) EXPECT_EQ(mix_sel.source_index[j], j);

  const auto smpl = names_of({"pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
                              "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck",
                              "left_collar", "right_collar", "head", "left_shoulder", "right_shoulder",
                              "left_elbow", "right_elbow", "left_wrist", "right_wrist"});
  const kpe::KpSelection smpl_sel = kpe::select_kp_joints(kpe::joint_map_by_name(smpl, "smpl.bvh"), smpl, "smpl.bvh");
  EXPECT_EQ(smpl_sel.skeleton->name, "kp15");
  // The SMPL body indices of the KP joints (engine/motion/skeleton.cpp).
  EXPECT_EQ(smpl_sel.source_index, (std::vector<int>{0, 1, 2, 4, 5, 10, 11, 12, 16, 17, 15, 18, 19, 20, 21}));
}

TEST(JointMap, UnknownNamingListsMissingJoints) {
  auto names = names_of({"Hips", "LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg", "LeftToeBase", "RightToeBase",
                         "Neck1", "LeftArm", "RightArm", "Head", "LeftForeArm", "RightForeArm"});
  try {
    kpe::joint_map_by_name(names, "odd.bvh");
    ADD_FAILURE() << "no error";
  } catch (const kpe::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "odd.bvh: skeleton fits no built-in joint naming (closest: cmu, missing KP joints left_wrist, "
              "right_wrist); give a joint map file");
  }
}

TEST(JointMap, MapFile) {
  const std::string text =
      "# a custom rig\n"
      "pelvis = Root\n"
      "left_hip = L_Thigh   # hip joint\n"
      "right_hip=R_Thigh\n"
      "left_knee = L_Calf\n right_knee = R_Calf\n"
      "left_foot = L_Toe\nright_foot = R_Toe\n"
      "\n"
      "neck = Neck2\nleft_shoulder = L_Arm\nright_shoulder = R_Arm\nhead = Head_End\n"
      "left_elbow = L_Fore\nright_elbow = R_Fore\nleft_wrist = L_Hand\r\nright_wrist = R_Hand\n";
  const kpe::JointMap map = kpe::parse_joint_map(text, "rig.map");
  EXPECT_EQ(map.naming, "rig.map");
  EXPECT_EQ(map.source[kpe::index(Joint::pelvis)], "Root");
  EXPECT_EQ(map.source[kpe::index(Joint::left_hip)], "L_Thigh");
  EXPECT_EQ(map.source[kpe::index(Joint::right_hip)], "R_Thigh");
  EXPECT_EQ(map.source[kpe::index(Joint::left_wrist)], "L_Hand");
  EXPECT_EQ(map.source[kpe::index(Joint::head)], "Head_End");
  EXPECT_TRUE(map.source[kpe::index(Joint::left_eye)].empty());

  auto expect_map_error = [](const std::string& t, const std::string& expected) {
    try {
      kpe::parse_joint_map(t, "rig.map");
      ADD_FAILURE() << "no error, expected " << expected;
    } catch (const kpe::InputError& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
  };
  expect_map_error("# x\nleft_wrist L_Hand\n", "rig.map:2: expected 'kp_joint = source_joint', found 'left_wrist L_Hand'");
  expect_map_error("\n\nleft_wirst = L_Hand\n",
                   "rig.map:3: unknown KP joint 'left_wirst' (known: pelvis, left_hip, right_hip, left_knee, "
                   "right_knee, left_foot, right_foot, neck, left_shoulder, right_shoulder, head, left_elbow, "
                   "right_elbow, left_wrist, right_wrist, left_eye, right_eye)");
  expect_map_error("left_wrist =  # none\n", "rig.map:1: left_wrist has no source joint");
  expect_map_error("left_wrist = A\n# c\nleft_wrist = B\n", "rig.map:3: left_wrist given again (first on line 1)");
  std::string without_wrists = text.substr(0, text.find("left_wrist"));
  expect_map_error(without_wrists, "rig.map: joint map misses KP joints left_wrist, right_wrist");

  // Selection against a skeleton that lacks a mapped joint, and one eye only.
  std::vector<std::string> names = {"Root", "L_Thigh", "R_Thigh", "L_Calf", "R_Calf", "L_Toe", "R_Toe", "Neck2",
                                    "L_Arm", "R_Arm", "Head_End", "L_Fore", "R_Fore", "L_Hand", "R_Hand"};
  EXPECT_EQ(kpe::select_kp_joints(map, names, "rig.bvh").skeleton->name, "kp15");
  names[13] = "L_Palm";
  try {
    kpe::select_kp_joints(map, names, "rig.bvh");
    ADD_FAILURE() << "no error";
  } catch (const kpe::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "rig.bvh: joint 'L_Hand' (KP left_wrist in joint map rig.map) is not in the skeleton");
  }
  EXPECT_THROW(kpe::select_kp_joints(kpe::parse_joint_map(text + "left_eye = L_Eye\n", "rig.map"), names, "rig.bvh"),
               kpe::InputError);
}

TEST(JointMap, Kp15LacksExactlyTheEyePhrases) {
  const kpe::Skeleton& kp15 = kpe::skeleton_by_name("kp15");
  EXPECT_TRUE(kp15.accepts(15));
  for (kpe::Profile profile : kpe_test::kProfiles) {
    const kpe::Catalog& catalog = kpe::Catalog::get(profile);
    const std::vector<uint8_t> available = kpe::phrase_availability(kp15, catalog);
    int unavailable = 0;
    for (int c = 0; c < catalog.size(); ++c) {
      const bool reads_eye = catalog[c].id().find("eye") != std::string::npos;
      EXPECT_EQ(available[c], reads_eye ? 0 : 1) << catalog[c].id();
      unavailable += available[c] == 0;
    }
    EXPECT_GT(unavailable, 0);
    // The same columns as smpl, which also lacks only the eyes.
    EXPECT_EQ(available, kpe::phrase_availability(kpe::skeleton_by_name("smpl"), catalog));
  }
}

TEST(JointMap, GatherKeepsKpOrder) {
  const kpe::KpSelection sel{&kpe::skeleton_by_name("kp15"), {2, 0, 1}};
  const std::vector<float> joints = {0, 1, 2, 10, 11, 12, 20, 21, 22,   // frame 0
                                     30, 31, 32, 40, 41, 42, 50, 51, 52};  // frame 1
  EXPECT_EQ(kpe::gather_kp_joints(sel, joints.data(), 2, 3),
            (std::vector<float>{20, 21, 22, 0, 1, 2, 10, 11, 12, 50, 51, 52, 30, 31, 32, 40, 41, 42}));
}

// --- units ------------------------------------------------------------------

}  // namespace
