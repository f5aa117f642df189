# study: accuracy-vs-time studies (issue 11). Runs scenes through sim/run.h's
# simulate, reads their stats.csv and particle frames, writes table1.csv/md,
# per-frame series and the paper's Figs. 3/6 (preview renderer); plots come
# from scripts/plot_study.py.
file(GLOB STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vslsph_study STATIC ${STUDY_SOURCES})
target_include_directories(vslsph_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vslsph_study PUBLIC vslsph_render vslsph_sim PRIVATE fmt::fmt)
target_compile_definitions(vslsph_study PRIVATE
  VSLSPH_PLOT_STUDY_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_study.py")
