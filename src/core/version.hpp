#pragma once
/// What build of graspcell this is: the project version and the git revision
/// it was built from (`graspcell --version`). Defined in graspcell_version,
/// apart from graspcell_core, so that a new revision relinks only what links it.

namespace graspcell {

/// The project version, "MAJOR.MINOR.PATCH" (project(VERSION) in CMakeLists.txt).
const char* version();

/// The git revision of the source tree at the last build: its commit's first
/// 12 hex digits, with "-dirty" appended when tracked files differed from
/// that commit; "unknown" when the source tree is no git checkout or git is
/// missing (cmake/git_revision.cmake, run at every build).
const char* git_revision();

}  // namespace graspcell
