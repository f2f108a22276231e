//! hialpha-train: the std tool around the core (campaigns, identification, diagnosis, simulation).
