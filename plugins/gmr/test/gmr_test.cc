// placeholder
#include <gtest/gtest.h>
TEST(Gmr, Placeholder) {}
