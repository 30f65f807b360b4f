// The mesh store through the public ABI: copies in and out, attributes, ownership, errors.
#include "shape_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace delone;

TEST(MeshApi, PositionsAndTrianglesRoundTripByCopy) {
  const auto s = test::icosphere(2.0, 2);
  Mesh m = test::to_mesh(s);
  EXPECT_EQ(m.vertex_count(), s.positions.size() / 3);
  EXPECT_EQ(m.triangle_count(), 320u);
  EXPECT_EQ(m.positions(), s.positions);
  EXPECT_EQ(m.triangles(), s.triangles);
  Mesh copy = m; // delone_mesh_clone
  m.set_triangles({});
  EXPECT_EQ(m.triangle_count(), 0u);
  EXPECT_EQ(copy.triangle_count(), 320u);
}

TEST(MeshApi, AttributesOfBothDomainsAndTypes) {
  Mesh m = test::to_mesh(test::icosphere(1.0, 1), true);
  std::vector<uint32_t> region(m.triangle_count());
  for (size_t i = 0; i < region.size(); ++i)
    region[i] = uint32_t(i % 7);
  m.set_attribute("_REGION", DELONE_DOMAIN_FACE, 1, region);
  const auto attrs = m.attributes();
  ASSERT_EQ(attrs.size(), 2u);
  EXPECT_STREQ(attrs[0].name, "NORMAL");
  EXPECT_EQ(attrs[0].components, 3u);
  EXPECT_EQ(attrs[1].domain, DELONE_DOMAIN_FACE);
  EXPECT_EQ(attrs[1].scalar, DELONE_SCALAR_UINT32);
  EXPECT_EQ(m.attribute<uint32_t>("_REGION", DELONE_DOMAIN_FACE), region);
  EXPECT_FALSE(m.has_attribute("_REGION", DELONE_DOMAIN_VERTEX));
  // Replacing triangles drops face attributes (their count would no longer match).
  m.set_triangles(m.triangles());
  EXPECT_FALSE(m.has_attribute("_REGION", DELONE_DOMAIN_FACE));
  EXPECT_TRUE(m.has_attribute("NORMAL"));
}

TEST(MeshApi, WrongSizesAndNullsAreRejectedWithMessages) {
  Mesh m = test::to_mesh(test::icosphere(1.0, 0));
  std::vector<float> short_normals(3 * 5);
  const delone_status s = delone_mesh_set_attribute(m.get(), "NORMAL", DELONE_DOMAIN_VERTEX,
                                                    DELONE_SCALAR_FLOAT32, 3, short_normals.data(), 5);
  EXPECT_EQ(s, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(delone_last_error(), "attribute 'NORMAL' has 5 elements, the mesh has 12 vertices");
  EXPECT_EQ(delone_mesh_set_attribute(m.get(), "X", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 5,
                                      short_normals.data(), 12),
            DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(delone_last_error(), "attribute 'X' has 5 components; 1 to 4 are allowed");
  EXPECT_EQ(delone_mesh_get_positions(m.get(), nullptr, 3), DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(delone_last_error(), "capacity 3 is below the 12 vertices");
  EXPECT_EQ(delone_mesh_vertex_count(nullptr), 0u);
  EXPECT_EQ(delone_mesh_clone(nullptr, nullptr), DELONE_ERROR_INVALID_ARGUMENT);
  delone_mesh_destroy(nullptr); // a no-op
}

TEST(MeshApi, NaNPositionsAndOutOfRangeIndicesAreBadInput) {
  Mesh m;
  std::vector<double> p = {0, 0, 0, 1, 0, 0, 0, std::nan(""), 0};
  EXPECT_EQ(delone_mesh_set_positions(m.get(), p.data(), 3), DELONE_ERROR_BAD_INPUT);
  EXPECT_STREQ(delone_last_error(), "vertex 2 has a non-finite coordinate");
  p[7] = 1;
  m.set_positions(p);
  const uint32_t t[3] = {0, 1, 3};
  EXPECT_EQ(delone_mesh_set_triangles(m.get(), t, 1), DELONE_ERROR_BAD_INPUT);
  EXPECT_STREQ(delone_last_error(), "triangle 0 refers to vertex 3 but the mesh has 3 vertices");
  EXPECT_EQ(m.triangle_count(), 0u);
}

TEST(MeshApi, AbiVersionMatchesHeader) {
  EXPECT_EQ(delone_abi_version() >> 16, uint32_t(DELONE_ABI_MAJOR));
  EXPECT_EQ(delone_abi_version(), uint32_t(DELONE_ABI_VERSION));
  EXPECT_STREQ(delone_status_name(DELONE_ERROR_ABI_MISMATCH), "ABI mismatch");
}
