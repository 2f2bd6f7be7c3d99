#pragma once
// Savitzky-Golay filtering as scipy.signal.savgol_filter(x, window, order, deriv, delta,
// mode="interp") computes it, which is what nuPlan's comfort metrics call:
//  - interior samples: the least-squares polynomial of `order` over a window of `window`
//    samples, evaluated (or differentiated `deriv` times) at the sample. An odd window is
//    centred; an even window (scipy >= 1.8) covers i - w/2 + 1 .. i + w/2 and is evaluated
//    half a sample late, at i + 0.5;
//  - the first and last floor(w/2) samples: the polynomial fitted to the first (last) w
//    samples, evaluated on the grid;
//  - the window shrinks to the signal length; outputs are rounded to 8 decimals.
#include <vector>

namespace onestack::sim {

// Throws std::invalid_argument when order >= the (shrunk) window or deriv > order.
std::vector<double> savgol(const std::vector<double>& x, int window, int order, int deriv = 0, double delta = 1.0);

}  // namespace onestack::sim
