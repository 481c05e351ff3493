// Small pieces of the command line that main.cpp would otherwise repeat: strict numbers for
// option values, --no-clobber, the files an interrupted run leaves, and the closing summary.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pba {

// A decimal count >= 0 ("4"); InputError "OPTION: expected a count >= 0, got 'TEXT'" otherwise.
int parse_count(const std::string& text, const std::string& option);

// "SUB" when argv[1] is a word that names no subcommand: the message, with a suggestion.
std::string unknown_subcommand_message(const std::string& word,
                                       const std::vector<std::string>& subcommands);

// --no-clobber: InputError naming the first output that already exists. `files` are files the
// run would write; `dirs` pairs a directory with the name prefix of the files it would write
// there ("frame_", "phyxels_"); empty paths are skipped.
void check_no_clobber(const std::vector<std::string>& files,
                      const std::vector<std::pair<std::string, std::string>>& dirs);

// Files in `dirs` changed at or after `since`: what an interrupted run leaves behind, one line
// per directory ("out/png: 12 files, frame_00000.png to frame_00011.png"); empty when none.
std::vector<std::string> files_left(const std::vector<std::string>& dirs,
                                    std::filesystem::file_time_type since);

}  // namespace pba
