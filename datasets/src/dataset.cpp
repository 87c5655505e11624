#include "robicp/datasets/dataset.hpp"

namespace robicp::study {

const char* to_string(Environment e) {
  switch (e) {
    case Environment::Structured: return "structured";
    case Environment::SemiStructured: return "semi-structured";
    case Environment::Unstructured: return "unstructured";
    case Environment::Unknown: break;
  }
  return "unknown";
}

}  // namespace robicp::study
