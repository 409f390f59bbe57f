"""The synthetic campaign of the tests: :func:`classifier.campaign.synthetic.write_campaign`."""
from classifier.campaign.synthetic import write_campaign  # noqa: F401
