#pragma once
// File names made from user text (specimen ids, morph series entries; docs/reliability.md):
// every writer that turns such text into a file or folder name goes through safe_file_name(),
// so a name can never leave the run folder, hide as a dot file, or be a reserved device name.
#include <string>
#include <vector>

namespace fdaqc {

/// `name` as one path component that stays where it is put: every byte outside
/// [A-Za-z0-9_.+-] and outside valid UTF-8 sequences of non-ASCII characters is written as
/// %XX (so '/', '\\', '%', ':', control characters and spaces are encoded and the encoding is
/// one-to-one); a leading '.' is encoded (no "..", no hidden files); a Windows reserved device
/// name (CON, NUL, COM1, ... with or without extension) gets its first letter encoded; an empty
/// name becomes "%00" (never produced by ids, which are non-empty); names longer than 150 bytes are
/// cut at a character boundary and end in '~' plus a hash of the whole name. Never throws.
std::string safe_file_name(const std::string& name);

/// safe_file_name() of each name. Throws InputError naming both names (and `what`, e.g. the
/// manifest) when two of them give the same file name, compared case-insensitively since
/// macOS and Windows file systems are.
std::vector<std::string> safe_file_names(const std::vector<std::string>& names,
                                         const std::string& what);

}  // namespace fdaqc
