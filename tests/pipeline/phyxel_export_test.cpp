// The PLY export adds a `plastic` property (|eps_p|_F) after the body index when a body is
// plastic, and leaves the elastic layout as it was.
#include "pipeline/phyxel_export.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pba {
namespace {

Phyxels two_phyxels() {
  Phyxels p;
  p.rest = p.position = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  p.velocity = {Vec3::Zero(), Vec3::Zero()};
  p.body = {0, 0};
  return p;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PhyxelExport, PlasticStrainNormIsALastProperty) {
  const std::string dir = ::testing::TempDir();
  const std::vector<Mat3> f(2, Mat3::Identity());
  Phyxels p = two_phyxels();
  write_phyxel_ply(dir + "/elastic.ply", p, f);
  EXPECT_EQ(read_all(dir + "/elastic.ply").find("plastic"), std::string::npos);

  p.plastic_strain = {Mat3::Zero(), Mat3::Zero()};
  p.plastic_strain[1](0, 1) = p.plastic_strain[1](1, 0) = 0.03;
  write_phyxel_ply(dir + "/plastic.ply", p, f);
  const std::string text = read_all(dir + "/plastic.ply");
  const std::string end = "property uchar body\nproperty float plastic\nend_header\n";
  const auto at = text.find(end);
  ASSERT_NE(at, std::string::npos);
  const std::size_t data = at + end.size(), record = 8 * 4 + 1 + 4;
  ASSERT_EQ(text.size(), data + 2 * record);
  float value[2];
  for (int i = 0; i < 2; ++i) std::memcpy(&value[i], text.data() + data + i * record + 33, 4);
  EXPECT_EQ(value[0], 0.0f);
  EXPECT_FLOAT_EQ(value[1], static_cast<float>(std::sqrt(2.0) * 0.03));
}

}  // namespace
}  // namespace pba
