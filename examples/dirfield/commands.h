// The dirfield program's sub-commands, one file each.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_COMMANDS_H
#define DIRFIELD_COMMANDS_H

#include "cli.h"

#include <vector>

namespace cli {
const Command& info_command();
const Command& normals_command();
const Command& field_command();
const Command& render_command();
const Command& polar_command();
const Command& map_command();
const Command& streamlines_command();
const Command& texture_command();
const Command& export_command();

/// Every command, in the order of the program's overview.
inline const std::vector<const Command*>& all_commands() {
  static const std::vector<const Command*> all = {&info_command(),  &normals_command(),     &field_command(),
                                                  &polar_command(), &map_command(),         &streamlines_command(),
                                                  &texture_command(), &render_command(), &export_command()};
  return all;
}
}  // namespace cli

#endif  // DIRFIELD_COMMANDS_H
