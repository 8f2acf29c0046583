// Every algorithm instantiated for a model file of 3 states (models/file_model.hpp,
// FixedSizeFileModel; model/model_impl.hpp), in a translation unit of its own so that the sizes
// compile in parallel.
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip::models {

Model make_file_model_3(std::shared_ptr<const ModelInfo> info, std::shared_ptr<const FilePrograms> programs) {
  return make_model<FixedSizeFileModel<3>>(std::move(info), std::move(programs));
}

}  // namespace stickslip::models
