// Text a user supplies: a file named by a path (a config, a model file), read with the guards a
// path from a command line needs, and text quoted in one-line messages.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace stickslip {

/// The whole of the regular file `file`, at most `max_bytes` long. A path that is not a regular
/// file is refused before anything is read (a FIFO would block the reader, /dev/zero never ends, a
/// folder has no text); a regular file is read to its end whatever size stat() reports (files in
/// /proc report 0). `what` opens every message ("config file", "model file"); the path in a
/// message has its control characters escaped (one_line).
/// @throws InputError "WHAT PATH: ...": an empty path, no such file, no permission, a folder,
/// FIFO, device or socket (named as such), more than `max_bytes` bytes, a read error.
std::string read_text_file(const std::filesystem::path& file, std::string_view what,
                           std::size_t max_bytes);

/// `text` with control characters as escapes (`\n`, `\t`, `\r`, `\xNN`), so that a message that quotes
/// user input stays one line: toml++ quotes what it saw ("saw 'n\n'"), a quoted TOML key or a
/// command-line argument may hold any character.
std::string one_line(std::string_view text);

}  // namespace stickslip
