// robicp: the command line tool. Thin: each sub-command lives in its own file.
#include <iostream>

#include "commands.hpp"
#include "robicp/error.hpp"
#include "robicp/util/memory.hpp"

int main(int argc, char** argv) {
  robicp::retain_freed_memory();  // study, map and register free and reallocate buffers per registration
  robicp::map_heap_in_huge_pages(256u << 20);  // a page fault per 2 MiB instead of per 4 KiB
  CLI::App app{"robicp: robust point cloud registration (ICP with the 14 outlier filters of Babin et al. 2019)"};
  app.require_subcommand(1);
  robicp::cli::add_register_command(app);
  robicp::cli::add_list_command(app);
  robicp::cli::add_study_command(app);
  robicp::cli::add_report_command(app);
  robicp::cli::add_tune_command(app);
  robicp::cli::add_map_commands(app);
  robicp::cli::add_export_command(app);
  robicp::cli::add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const robicp::Error& e) {
    std::cerr << "robicp: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {  // an allocation no check foresaw: still a message, not an abort
    std::cerr << "robicp: error: out of memory (" << robicp::format_bytes(robicp::available_memory())
              << " available): subsample the input or give robicp more memory\n";
    return 1;
  }
  return 0;
}
