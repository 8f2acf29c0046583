#include "stickslip/requests/analyze.hpp"

namespace stickslip {

const FieldTable<AnalyzeRequest>& AnalyzeRequest::fields() {
  static const FieldTable<AnalyzeRequest> t;
  return t;
}

}  // namespace stickslip
