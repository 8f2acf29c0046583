// The file model with set-valued contacts ([model.contacts], models/file_model.hpp): every
// algorithm instantiated for it (model/model_impl.hpp), the integrator in contact modes.
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip::models {
Model make_file_contact_model(std::shared_ptr<const ModelInfo> info,
                              std::shared_ptr<const FilePrograms> programs) {
  return make_model<FileContactModel>(std::move(info), std::move(programs));
}
}  // namespace stickslip::models
