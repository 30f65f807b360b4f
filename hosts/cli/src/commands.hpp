// The delone CLI's commands; each returns the process exit code.
#pragma once

#include "progress_display.hpp"

#include <delone/delone.hpp>

#include <string>
#include <vector>

namespace delone::cli {

struct RunArgs {
  std::string op;
  std::vector<std::string> inputs;
  std::string output;
  std::vector<std::string> sets;
  std::string params_file;
  std::string params_json;
  std::string report_file;
  std::string output_format;
  ProgressMode progress = ProgressMode::Auto;
  bool ascii = false, embed = false;
};

int command_ops(const Engine& engine, bool json);
int command_help(const Engine& engine, const std::string& op);
int command_run(const Engine& engine, const RunArgs& args, Job& job);
int command_convert(const std::string& in, const std::string& out, bool ascii, bool embed, bool keep_local);
int command_info(const Engine& engine, const std::string& file, bool json);

// Writes text to a file atomically (temporary beside it, then rename).
bool write_text_atomically(const std::string& path, const std::string& text, std::string& error);

} // namespace delone::cli
