# server/: fightd (see the server issue). Nothing here yet.
