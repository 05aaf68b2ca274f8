#include <gtest/gtest.h>
TEST(BvhPlaceholder, Compiles) {}
