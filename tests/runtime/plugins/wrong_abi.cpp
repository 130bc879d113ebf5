// A plugin built as if against another SDK: its ABI version is not the runtime's.
#include "servoflow/plugin.hpp"

namespace {
class Nothing : public servoflow::Block {
  void configure(servoflow::ConfigureContext&) override {}
  servoflow::Status step(const servoflow::StepContext&) override { return servoflow::Status::ok(); }
};
}  // namespace

SERVOFLOW_PLUGIN("wrongabi", SERVOFLOW_BLOCK("wrongabi.nothing", Nothing, "never loads"))
