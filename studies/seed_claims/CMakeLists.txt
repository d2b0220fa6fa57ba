peglab_study(seed_claims SOURCES src/seed_claims.cpp
             DEPENDS peglab::study_learning peglab::study_landscape peglab::study_disturbance)
