# The accuracy/time study (docs/accuracy.md): sweeps over the reference renderer's
# accuracy knobs and the peers, against one ground truth, with CSV/JSON/gnuplot output.
add_library(adsx_accuracy STATIC pareto.cpp accuracy_sweep.cpp accuracy_peers.cpp accuracy_output.cpp)
adsx_module_headers(adsx_accuracy accuracy)
target_link_libraries(adsx_accuracy PUBLIC adsx_render adsx_compare adsx_backends adsx_scene
                      adsx_exporters_common adsx_config)
