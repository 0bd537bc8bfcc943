// libFuzzer target: the checkpoint reader (app/io/checkpoint.cpp) and the
// backends' restore() (physics/*_backend.cpp).
//
// Input: the bytes of a checkpoint file. Files with the right magic get
// their two CRCs recomputed before decoding, so that mutations reach the
// payload parser instead of stopping at the checksum (the checksum paths
// are covered by tests/app/io/test_checkpoint.cpp). The same bytes are also
// offered as a backend state to a reference and a Box2D backend of three discs.
// Oracles: a refusal is a CheckpointError naming the file (decode) or a
// std::runtime_error (restore); after a restore that is accepted, ten steps
// run without a crash. Anything else is a finding.
#include "physics/reference/reference_backend.hpp"
#include "physics/box2d/box2d_backend.hpp"
#include "app/io/checkpoint.hpp"
#include "app/driver/guard.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_checkpoint finding: %s\n", what.c_str());
  std::abort();
}

trayseg::DiscState three_discs() {
  trayseg::DiscState d;
  d.resize(3);
  const double x[] = {5, 20, 35}, y[] = {5, 10, 15};
  for (int i = 0; i < 3; ++i) {
    d.x[i] = x[i]; d.y[i] = y[i]; d.vx[i] = 1; d.vy[i] = -1;
    d.diameter[i] = i == 0 ? 1.0 : 0.7;
    d.species[i] = i == 0 ? 0 : 1;
    d.fixed[i] = 0;
  }
  return d;
}

// As trayseg resume does: restore, then the guard on the restored state,
// then steps.
void offer_blob(trayseg::Backend& b, const std::vector<std::uint8_t>& blob) {
  try {
    b.restore(blob);
  } catch (const std::runtime_error&) {
    return;
  } catch (const std::exception& e) {
    finding(b.name() + " restore: not a std::runtime_error: " + e.what());
  }
  trayseg::DiscState s;
  b.read_state(s);
  if (trayseg::check_state(s, b.model(), b.name(), trayseg::GuardLimits{})) return;
  b.advance(10);
  b.read_state(s);
}

trayseg::Model model(double dt) {
  trayseg::Model m;
  m.dt = dt;
  return m;
}

}  // namespace

// TRAYSEG_FUZZ_SEEDS=DIR: write seeds (a checkpoint of each backend and
// the bare backend states) into DIR, so that the corpus always has the
// current format.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("TRAYSEG_FUZZ_SEEDS");
  if (!dir) return 0;
  const trayseg::DiscState init = three_discs();
  int k = 0;
  for (const bool box : {false, true}) {
    auto b = box ? trayseg::make_box2d_backend(model(1e-3), init, trayseg::Box2DOptions{})
                 : trayseg::make_reference_backend(model(1e-4), init, trayseg::ReferenceOptions{});
    b->advance(20);
    trayseg::Checkpoint c;
    c.program_version = trayseg::trayseg_version();
    c.scenario_source = "seed.toml";
    c.scenario_toml = "[run]\nduration = 1.0\n";
    c.backend = b->name();
    c.step = b->step_count();
    c.init = init;
    c.backend_state = b->save();
    c.videos = {{"video.mp4", 0, 3}};
    const std::vector<std::uint8_t> file = trayseg::encode_checkpoint(c);
    for (const std::vector<std::uint8_t>* bytes : {&file, static_cast<const std::vector<std::uint8_t>*>(&c.backend_state)}) {
      const std::string path = std::string(dir) + "/seed" + std::to_string(k++) + ".bin";
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (!f) finding("cannot write " + path);
      std::fwrite(bytes->data(), 1, bytes->size(), f);
      std::fclose(f);
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 32 && std::memcmp(bytes.data(), "TRAYSGCK", 8) == 0) {
    const std::uint32_t pc = trayseg::crc32(bytes.data() + 32, bytes.size() - 32);
    std::memcpy(bytes.data() + 24, &pc, 4);
    const std::uint32_t hc = trayseg::crc32(bytes.data(), 28);
    std::memcpy(bytes.data() + 28, &hc, 4);
  }
  try {
    const trayseg::Checkpoint c = trayseg::decode_checkpoint(bytes, "fuzz.bin");
    (void)trayseg::encode_checkpoint(c);
  } catch (const trayseg::CheckpointError& e) {
    const std::string msg = e.what();
    if (msg.rfind("fuzz.bin: ", 0) != 0 || msg.size() < 20) finding("unclear refusal: '" + msg + "'");
  } catch (const std::exception& e) {
    finding(std::string("not a CheckpointError: ") + e.what());
  }
  static const trayseg::DiscState init = three_discs();
  auto ref = trayseg::make_reference_backend(model(1e-4), init, trayseg::ReferenceOptions{});
  offer_blob(*ref, std::vector<std::uint8_t>(data, data + size));
  auto box = trayseg::make_box2d_backend(model(1e-3), init, trayseg::Box2DOptions{});
  offer_blob(*box, std::vector<std::uint8_t>(data, data + size));
  return 0;
}
