#pragma once
// Standard (preferred) spring-wire diameters, 0.10–2.00 mm: the SI column of the "preferred wire
// diameters" table in R. L. Norton, Machine Design: An Integrated Approach (spring chapter), which
// spring makers stock in music wire and 302 stainless. The paper's 0.4 mm and 0.7 mm wires are in
// it. The tuner enumerates these unless it is given its own list.
#include <span>

namespace foldhand::optimize::springs {

// Diameters in metres, ascending.
std::span<const double> standard_wire_diameters_m();

}  // namespace foldhand::optimize::springs
