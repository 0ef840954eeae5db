# The batched decoder's kernels (host/decode/ops/ runs them; their CPU forms
# are engine/decode/ops/). linear comes as texel (x and w read as vec4
# texels), vec4 (k a multiple of 4, storage buffers) and scalar (any k).
set(decode_includes ${CMAKE_CURRENT_SOURCE_DIR}/flat_index.glsl ${CMAKE_CURRENT_SOURCE_DIR}/gelu.glsl
                    ${CMAKE_CURRENT_SOURCE_DIR}/packed_offsets.glsl)
kpe_add_spirv_library(kpe_decode_linear_shaders NAMESPACE decode
                      SOURCES linear.comp
                      VARIANTS "texel LINEAR_VEC4 LINEAR_TEXEL" "vec4 LINEAR_VEC4" "scalar"
                      INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPENDS ${decode_includes})
# self_attention comes as quads (qkv read as rgba32f texels; widths
# multiples of 4) and plain (a storage buffer).
kpe_add_spirv_library(kpe_decode_attention_shaders NAMESPACE decode
                      SOURCES self_attention.comp
                      VARIANTS "quads ATTENTION_QUADS" "plain"
                      INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPENDS ${decode_includes})
# layer_norm comes as quads (x, gamma and beta read as rgba32f texels;
# width a multiple of 4) and plain.
kpe_add_spirv_library(kpe_decode_layer_norm_shaders NAMESPACE decode
                      SOURCES layer_norm.comp
                      VARIANTS "quads LAYER_NORM_QUADS" "plain"
                      INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPENDS ${decode_includes})
kpe_add_spirv_library(kpe_decode_shaders NAMESPACE decode
                      SOURCES add_sequence_rows.comp cross_attention.comp
                      INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPENDS ${decode_includes})
# indexed_rows (a model graph's token layouts) comes as gather and scatter.
kpe_add_spirv_library(kpe_decode_indexed_rows_shaders NAMESPACE decode
                      SOURCES indexed_rows.comp
                      VARIANTS "gather" "scatter INDEXED_ROWS_SCATTER"
                      INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPENDS ${decode_includes})
target_link_libraries(kpe_decode_shaders PUBLIC kpe_decode_linear_shaders kpe_decode_attention_shaders
                                                 kpe_decode_layer_norm_shaders kpe_decode_indexed_rows_shaders)
