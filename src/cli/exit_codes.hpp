#pragma once
// Exit codes of the needlesteer executable (documented in docs/cli.md#exit-codes).
namespace needlesteer::exit_code {
inline constexpr int kOk = 0;
inline constexpr int kRuntimeFailure = 1;  // I/O, database, or an internal error
inline constexpr int kUsage = 2;           // bad command line (CLI11's parse errors)
inline constexpr int kBadInput = 3;        // bad study file, mesh, database of another program
inline constexpr int kInterrupted = 130;   // stopped by SIGINT/SIGTERM (finished trials kept)
}  // namespace needlesteer::exit_code
