#pragma once
// What `layerlens` exits with (docs/cli.md). One meaning each, for every command.
namespace ll::cli {

inline constexpr int kExitOk = 0;            // done
inline constexpr int kExitInternal = 1;      // an internal error (a bug, out of memory, a failed write)
inline constexpr int kExitBadInput = 2;      // bad input or usage: the message names the file/option
inline constexpr int kExitTargetMissed = 3;  // ran, but a measured target was not met (`eval`)

}  // namespace ll::cli
