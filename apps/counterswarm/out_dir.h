// The one policy for an --out run directory that already exists (README "The command
// line"): every verb that writes a run directory refuses a non-empty one unless --force
// (perimeter train / train also continue it with --resume). --force deletes the previous
// contents first, so the directory holds only the new run; it deletes only a directory a
// counterswarm verb wrote (one with our meta.json), never an arbitrary folder.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace counterswarm::app {

/// Adds --force ("replace an existing run directory in --out").
void AddForceFlag(CLI::App& cmd, bool* force);

/// Checks `out` before a verb writes its run there: absent or empty is fine; a non-empty
/// directory is an error naming it and the flags (--force, plus --resume where
/// `resume_hint`), unless `force`, which empties it (only a counterswarm run directory).
/// Call it after every other input is validated, so bad input never deletes a run.
void PrepareOutDir(const std::string& out, bool force, bool resume_hint = false);

}  // namespace counterswarm::app
