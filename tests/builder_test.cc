#include <gtest/gtest.h>
TEST(BuilderPlaceholder, Compiles) {}
