#include "robicp/support/gnuplot.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "robicp/error.hpp"

namespace robicp {

namespace fs = std::filesystem;

namespace {
// A POSIX shell word: single-quoted, with ' as '\''.
std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The exit status of a std::system() command; 127 is the shell's "command not found".
int exit_status(int raw) { return raw == -1 ? -1 : WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw); }
}  // namespace

Gnuplot::Gnuplot(std::string program) : program_(std::move(program)) {}

void Gnuplot::check_available() const {
  const int status = exit_status(std::system((shell_word(program_) + " --version >/dev/null 2>&1").c_str()));
  if (status != 0)
    throw Error("gnuplot is needed for the report's figures, but '" + program_ + "' cannot be run" +
                (status == 127 ? " (not found; install gnuplot, e.g. apt-get install gnuplot-nox)" : " (exit status " + std::to_string(status) + ")"));
}

const std::string& Gnuplot::png_terminal() const {
  if (terminal_.empty()) {
    const fs::path list = fs::temp_directory_path() / ("robicp-gnuplot-terminals-" + std::to_string(::getpid()));
    std::system((shell_word(program_) + " -e 'set terminal' >" + shell_word(list.string()) + " 2>&1").c_str());
    terminal_ = read_all(list.string()).find("pngcairo") != std::string::npos ? "pngcairo" : "png";
    fs::remove(list);
  }
  return terminal_;
}

void Gnuplot::run(const std::string& script) const {
  const fs::path path = fs::absolute(script);
  const std::string log = path.string() + ".log";
  const std::string cmd = "cd " + shell_word(path.parent_path().string()) + " && " + shell_word(program_) + " " +
                          shell_word(path.filename().string()) + " >" + shell_word(log) + " 2>&1";
  const int status = exit_status(std::system(cmd.c_str()));
  if (status != 0) {
    std::string messages = read_all(log);
    if (messages.size() > 2000) messages = "..." + messages.substr(messages.size() - 2000);
    throw Error("gnuplot ('" + program_ + "') failed on " + path.string() + " (exit status " + std::to_string(status) +
                (status == 127 ? ", not found" : "") + "):\n" + messages);
  }
  // Kept only when it says something (gnuplot warns on stderr even when it succeeds).
  if (fs::exists(log) && fs::file_size(log) == 0) fs::remove(log);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw Error(path + ": cannot write");
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace robicp
