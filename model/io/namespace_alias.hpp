#pragma once
// The stages above the model (calibration, optimisation, firmware, studies, CLI) name model/io's
// namespace foldhand::io and use it as io::…; every header of model/io includes this one alias.
namespace foldhand::model::io {}

namespace foldhand {
namespace io = model::io;
}  // namespace foldhand
