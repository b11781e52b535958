// The dirfield program's sub-commands, one file each.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_COMMANDS_H
#define DIRFIELD_COMMANDS_H

#include "cli.h"

namespace cli {
const Command& info_command();
const Command& normals_command();
const Command& field_command();
const Command& render_command();
const Command& polar_command();
const Command& map_command();
const Command& streamlines_command();
const Command& texture_command();
}  // namespace cli

#endif  // DIRFIELD_COMMANDS_H
