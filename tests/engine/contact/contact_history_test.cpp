#include "engine/contact/contact_history.hpp"

#include <gtest/gtest.h>

namespace ballast {
namespace {

TEST(ContactHistory, StoresLoadsAndOverwritesByKey) {
  ContactHistory h(3);
  for (std::int64_t a = 0; a < 500; ++a) {
    const double v[3] = {static_cast<double>(a), 1.0, -2.0};
    h.store({a, a + 1, 0}, v);
  }
  EXPECT_EQ(h.size(), 500u);
  double out[3];
  ASSERT_TRUE(h.load({42, 43, 0}, out));
  EXPECT_EQ(out[0], 42.0);
  EXPECT_FALSE(h.load({42, 43, 1}, out));  // the feature is part of the key
  EXPECT_FALSE(h.load({43, 42, 0}, out));
  const double w[3] = {9, 9, 9};
  h.store({42, 43, 0}, w);
  EXPECT_EQ(h.size(), 500u);
  ASSERT_TRUE(h.load({42, 43, 0}, out));
  EXPECT_EQ(out[2], 9.0);
  h.clear();
  EXPECT_EQ(h.size(), 0u);
  EXPECT_FALSE(h.load({42, 43, 0}, out));
}

}  // namespace
}  // namespace ballast
