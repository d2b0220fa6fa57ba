# stats is public: RunSummary holds its survival observations
peglab_study(learning SOURCES src/learning.cpp src/learning_report.cpp
             DEPENDS peglab::stats
             FIGURES learning_figures.py)
