#include "awefarm/core/error.hpp"

#include <gtest/gtest.h>

namespace awefarm {

TEST(InputError, MessageNamesFieldValueAndRule) {
  InputError e("aircraft.span", "-3", "must be > 0");
  EXPECT_STREQ(e.what(), "aircraft.span = -3: must be > 0");
  EXPECT_EQ(e.field(), "aircraft.span");
}

TEST(InputError, RequireThrowsOnlyWhenViolated) {
  EXPECT_NO_THROW(require(true, "x", 1.0, "must be > 0"));
  try {
    require(false, "tether.diameter", 0.0, "must be > 0");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "tether.diameter = 0: must be > 0");
  }
}

}  // namespace awefarm
