#pragma once
// A tiny gnuplot driver: the report writes each figure's data and script into its output folder (so a
// figure can be re-plotted or restyled by hand) and runs gnuplot on the script.
#include <string>

namespace robicp {

class Gnuplot {
 public:
  // `program`: the gnuplot executable (a name looked up in PATH, or a path).
  explicit Gnuplot(std::string program = "gnuplot");
  const std::string& program() const { return program_; }

  // Throws robicp::Error naming the program if it cannot be run (not installed, not executable).
  void check_available() const;
  // The best PNG terminal gnuplot has: "pngcairo" if present, else "png". Asked once, then cached.
  const std::string& png_terminal() const;

  // Runs `program script` in the script's folder. Throws robicp::Error with the script's path, the exit
  // status and gnuplot's messages (kept next to the script as <script>.log) if it fails.
  void run(const std::string& script) const;

 private:
  std::string program_;
  mutable std::string terminal_;
};

// Writes `text` to `path`, replacing it; throws robicp::Error naming the path if it cannot.
void write_text(const std::string& path, const std::string& text);
// A string as a gnuplot single-quoted literal (' doubled).
std::string quoted(const std::string& s);

}  // namespace robicp
