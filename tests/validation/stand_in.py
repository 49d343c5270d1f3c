"""A campaign without physics for the validation sections' tests: each run's summary is a
function of its settings (`summary`, given by the test), and the names of the runs asked for
are kept in order."""
from validation.campaign import Campaign, Outcome


class StandInCampaign(Campaign):
    def __init__(self, out_dir, engine=None):
        super().__init__("no.fmu", out_dir, engine=engine)
        self.names = []

    def run(self, jobs, desc="runs"):
        self.names += [j.name for j in jobs]
        return {j.name: Outcome(j.name, self.summary(j.settings), None, f"cmd {j.name}")
                for j in jobs}

    @staticmethod
    def summary(settings) -> dict:
        raise NotImplementedError
