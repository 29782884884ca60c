#pragma once
//! Exit codes of the msp CLI (documented in the README; scripts rely on them).
namespace msp::exit_code {
inline constexpr int success = 0;
inline constexpr int internal_error = 1;  //!< a bug: an unexpected exception
inline constexpr int usage = 2;           //!< bad command line
inline constexpr int file_error = 3;      //!< a file cannot be read or written (missing, empty, truncated, garbage)
inline constexpr int invalid_mesh = 4;    //!< readable, but the mesh has defects the command cannot accept
inline constexpr int solver_failed = 5;   //!< a numerical method did not reach its tolerance
}  // namespace msp::exit_code
