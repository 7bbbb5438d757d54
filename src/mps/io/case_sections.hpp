#pragma once
/// The readers of the case's sections, each next to the settings it fills (internal to io/).
#include <set>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "mps/io/case.hpp"
#include "mps/io/table_reader.hpp"

namespace mps::io {

/// Checks the `name` a table gave (letters, digits, '_', '-', '.'; not among `names`, which it joins), for
/// the messages "is used by another <what>".
inline void check_name(TableReader& r, const std::string& name, std::set<std::string>& names,
                       std::string_view what) {
  if (!valid_name(name))
    r.problem("name", "use letters, digits, '_', '-' and '.' only");
  else if (!names.insert(name).second)
    r.problem("name", fmt::format("\"{}\" is used by another {}", name, what));
}

/// [pressure]: the scheme by name or by parts, its coefficients and the linear solver.
template <int Dim>
void read_pressure(TableReader& r, Case<Dim>& c);
/// One [[sensor]] table; `names` collects the sensor names so far (they must be unique).
void read_sensor(TableReader r, Case<2>& c, std::set<std::string>& names);
/// One [[sensor]] table of a 3D case: the sensors that have a 3D form so far.
void read_sensor(TableReader r, Case<3>& c, std::set<std::string>& names);
/// [geometry]: the fluid blocks and the walls.
void read_geometry(TableReader g, Case<2>& c);
/// [geometry] of a 3D case: fluid boxes, box tanks and box obstacles.
void read_geometry(TableReader g, Case<3>& c);
/// One [[body]] table (after [geometry] and [fluid]); `names` collects the body names so far.
void read_body(TableReader r, Case<2>& c, std::set<std::string>& names);

}  // namespace mps::io
