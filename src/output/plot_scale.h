// Internal to src/output (the figures, plot.h): what the layout and the drawing share of the
// scales.  The public half (colours, colour maps, ticks, tick labels) is declared in plot.h and
// defined in plot_scale.cpp with these.
#pragma once

#include <string>
#include <vector>

#include "output/plot.h"

namespace scarp::plot::impl {

// A colour channel 0..1 as 0..255 (clamped, rounded).
int to8(double c);
// v, or exactly 0 when it is 0 up to rounding on a grid of the given step.
double clean(double v, double step);
// Widens a zero or tiny span [a, b] around its value.
void widen(double& a, double& b);
// "⁻¹²": k in superscript digits.
std::string superscript(int k);
// v with up to 10 significant digits and a Unicode minus.
std::string plain_number(double v);

// A data value as an axis coordinate: itself, or log10 on a log axis (NaN for v <= 0).
double fwd(Scale s, double v);
// Whether v can be placed on the axis (finite; > 0 on a log axis).
bool valid(Scale s, double v);

// The labels of an axis' major ticks.
struct Labels {
  std::vector<std::string> text;
  std::string exponent;  // "×10⁶" when the labels share a power of ten
};
Labels linear_labels(const AxisTicks& t);
Labels log_labels(const AxisTicks& t);

}  // namespace scarp::plot::impl
