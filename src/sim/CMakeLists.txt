# pgdvio_sim: sources are added here as the stage is built.
