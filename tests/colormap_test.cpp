#include <lapdeform/colormap.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lapdeform {
namespace {

// Relative luminance (Rec. 709 weights on the sRGB bytes): viridis rises monotonically.
double luminance(const Rgb& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

TEST(Viridis, EndColoursAndClamping)
{
    EXPECT_EQ(viridis(0.0), (Rgb{68, 1, 84}));
    EXPECT_EQ(viridis(1.0), (Rgb{253, 231, 37}));
    EXPECT_EQ(viridis(0.5), (Rgb{33, 145, 140}));
    EXPECT_EQ(viridis(-3.0), viridis(0.0));
    EXPECT_EQ(viridis(7.0), viridis(1.0));
    EXPECT_EQ(viridis(std::numeric_limits<double>::quiet_NaN()), viridis(0.0));
}

TEST(Viridis, LuminanceIsMonotone)
{
    double previous = luminance(viridis(0.0));
    for (int k = 1; k <= 1000; ++k)
    {
        const double l = luminance(viridis(k / 1000.0));
        EXPECT_GE(l, previous - 0.5) << "t = " << k / 1000.0;  // half a byte of rounding
        previous = l;
    }
}

TEST(Viridis, ValuesMappedOverTheirRange)
{
    const auto colors = viridis({2.0, 4.0, 6.0}, 2.0, 6.0);
    EXPECT_EQ(colors[0], viridis(0.0));
    EXPECT_EQ(colors[1], viridis(0.5));
    EXPECT_EQ(colors[2], viridis(1.0));
    EXPECT_EQ(viridis({1.0, 5.0}, 3.0, 3.0)[1], viridis(0.0));
}

}  // namespace
}  // namespace lapdeform
