#include "host/joint/network_factory.h"

#include "host/decode/decoder_factory.h"
#include "host/decode/device_choice.h"
#include "host/encode/encoder_factory.h"

namespace kpe {

joint::NetworkFactory network_factory(const std::string& device, ThreadPool& pool) {
  choose_device(device);
  return {[device, &pool](const encode::EncoderWeights& w) { return make_encoder(device, w, pool); },
          [device, &pool](const decode::DecoderWeights& w, int64_t tokens) {
            return make_decoder(device, w, pool, tokens);
          }};
}

}  // namespace kpe
