#pragma once
/// The readers of the case's sections, each next to the settings it fills (internal to io/).
#include <set>
#include <string>

#include "mps/io/case.hpp"
#include "mps/io/table_reader.hpp"

namespace mps::io {

/// [pressure]: the scheme by name or by parts, its coefficients and the linear solver.
void read_pressure(TableReader& r, Case& c);
/// One [[sensor]] table; `names` collects the sensor names so far (they must be unique).
void read_sensor(TableReader r, Case& c, std::set<std::string>& names);
/// [geometry]: the fluid blocks and the walls.
void read_geometry(TableReader g, Case& c);
/// One [[body]] table (after [geometry] and [fluid]); `names` collects the body names so far.
void read_body(TableReader r, Case& c, std::set<std::string>& names);

}  // namespace mps::io
