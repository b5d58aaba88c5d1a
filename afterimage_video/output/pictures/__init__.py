"""Pictures composed for people: contact sheets, the test chart, an exhibition's rests and cards."""
